// Helpers for the world tests: reading data files, compiling a spec through a registry, and a
// breadth-first planner over WorldTask::Expand (the worlds' examples must be solvable).
#ifndef SYMBOLIZER_TESTS_SIM_WORLD_TEST_UTIL_H_
#define SYMBOLIZER_TESTS_SIM_WORLD_TEST_UTIL_H_

#include <optional>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "sim/world/world.h"
#include "tests/testing/test_files.h"

namespace symbolizer::sim::testing_util {

inline std::string SharedPath(const std::string& relative) {
  return std::string(SYMBOLIZER_SHARED_DIR) + "/" + relative;
}

// A shortest plan (action ids) or nullopt when none exists within `max_states` states.
inline std::optional<std::vector<ActionId>> BfsPlan(const WorldTask& task,
                                                    size_t max_states = 200000) {
  struct Node {
    State state;
    size_t parent;
    ActionId action;
  };
  std::vector<Node> nodes{{task.info().initial, 0, 0}};
  absl::flat_hash_map<std::vector<uint64_t>, size_t> seen{{task.info().initial.bits, 0}};
  ExpandResult out;
  for (size_t i = 0; i < nodes.size() && nodes.size() < max_states; ++i) {
    if (task.info().IsGoal(nodes[i].state.view())) {
      std::vector<ActionId> plan;
      for (size_t j = i; j != 0; j = nodes[j].parent) plan.push_back(nodes[j].action);
      return std::vector<ActionId>(plan.rbegin(), plan.rend());
    }
    const State parent = nodes[i].state;
    const StateView view = parent.view();
    if (!task.Expand(absl::MakeConstSpan(&view, 1), out).ok()) return std::nullopt;
    for (size_t j = 0; j < out.num_successors(); ++j) {
      State s(out.successor(j));
      if (seen.emplace(s.bits, nodes.size()).second)
        nodes.push_back({std::move(s), i, out.action[j]});
    }
  }
  return std::nullopt;
}

}  // namespace symbolizer::sim::testing_util

#endif  // SYMBOLIZER_TESTS_SIM_WORLD_TEST_UTIL_H_
