// Helpers shared by the PDDL tests: file reading and a plain breadth-first search over
// PddlTask::Expand (written here, independent of the search engines under test elsewhere).
#ifndef SYMBOLIZER_TESTS_PDDL_TEST_UTIL_H_
#define SYMBOLIZER_TESTS_PDDL_TEST_UTIL_H_

#include <optional>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/hash/hash.h"
#include "sim/pddl/pddl_world.h"
#include "tests/testing/test_files.h"

namespace symbolizer::pddl::testing {

// Shortest plan (action ids) to a goal state, or nullopt when none within `max_states`.
inline std::optional<std::vector<ActionId>> Bfs(const sim::PddlTask& task,
                                                size_t max_states = 2'000'000) {
  const TaskInfo& info = task.info();
  const size_t words = info.words_per_state();
  std::vector<std::vector<uint64_t>> states{info.initial.bits};
  std::vector<std::pair<int64_t, ActionId>> parent{{-1, 0}};
  absl::flat_hash_map<std::vector<uint64_t>, size_t> seen{{info.initial.bits, 0}};
  auto plan_to = [&](size_t i) {
    std::vector<ActionId> plan;
    for (int64_t j = static_cast<int64_t>(i); parent[j].first >= 0; j = parent[j].first) {
      plan.push_back(parent[j].second);
    }
    return std::vector<ActionId>(plan.rbegin(), plan.rend());
  };
  if (info.IsGoal(StateView{states[0], {}})) return plan_to(0);
  ExpandResult out;
  for (size_t head = 0; head < states.size() && states.size() < max_states; ++head) {
    std::vector<uint64_t> current = states[head];
    StateView view{current, {}};
    if (!task.Expand({&view, 1}, out).ok()) return std::nullopt;
    for (size_t j = 0; j < out.num_successors(); ++j) {
      StateView s = out.successor(j);
      std::vector<uint64_t> bits(s.bits.begin(), s.bits.end());
      if (bits.size() != words) return std::nullopt;
      auto [it, inserted] = seen.try_emplace(bits, states.size());
      if (!inserted) continue;
      states.push_back(bits);
      parent.emplace_back(static_cast<int64_t>(head), out.action[j]);
      if (info.IsGoal(StateView{states.back(), {}})) return plan_to(states.size() - 1);
    }
  }
  return std::nullopt;
}

}  // namespace symbolizer::pddl::testing

#endif  // SYMBOLIZER_TESTS_PDDL_TEST_UTIL_H_
