// PDDL helpers for the search tests: compile domain + problem files through the PDDL world,
// a minimal in-process SuccessorGenerator over a WorldTask, and plan validation by replay
// (PddlTask::Step from the initial state, then IsGoal).
#ifndef SYMBOLIZER_TESTS_SEARCH_PDDL_FIXTURE_H_
#define SYMBOLIZER_TESTS_SEARCH_PDDL_FIXTURE_H_

#include <memory>
#include <string>
#include <vector>

#include "core/successor/successor_generator.h"
#include "sim/pddl/pddl_world.h"
#include "sim/world/local_successor_generator.h"
#include "tests/testing/test_files.h"

namespace symbolizer::testing_search {

inline std::string Pddlgym(const std::string& rel) {
  return std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/" + rel;
}

inline absl::StatusOr<std::shared_ptr<const sim::PddlTask>> CompileText(
    const std::string& domain, const std::string& problem) {
  TaskSpec spec;
  spec.world = "pddl";
  spec.domain_pddl = domain;
  spec.problem_pddl = problem;
  return sim::PddlTask::Compile(spec);
}

// Straight to the world, no transport, no deadline.
class WorldSuccessors : public sim::LocalSuccessorGenerator {
 public:
  explicit WorldSuccessors(std::shared_ptr<const sim::WorldTask> task, size_t batch = 1)
      : LocalSuccessorGenerator(std::move(task), Deadline::Infinite(), nullptr, batch) {}
};

// True when `plan` replays from the initial state with Step and ends in a goal state.
inline bool ValidatesByReplay(const sim::WorldTask& task, const std::vector<ActionId>& plan) {
  return sim::PlanReachesGoal(task, plan);
}

}  // namespace symbolizer::testing_search

#endif  // SYMBOLIZER_TESTS_SEARCH_PDDL_FIXTURE_H_
