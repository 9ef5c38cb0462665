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
#include "tests/testing/test_files.h"

namespace symbolizer::testing_search {

inline std::string Pddlgym(const std::string& rel) {
  return std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/" + rel;
}

inline absl::StatusOr<std::shared_ptr<const sim::PddlTask>> CompileText(const std::string& domain,
                                                                       const std::string& problem) {
  TaskSpec spec;
  spec.world = "pddl";
  spec.domain_pddl = domain;
  spec.problem_pddl = problem;
  return sim::PddlTask::Compile(spec);
}

// Straight to the world, no transport (the test's own adapter, so this suite links only the
// PDDL world).
class WorldSuccessors : public SuccessorGenerator {
 public:
  explicit WorldSuccessors(std::shared_ptr<const sim::WorldTask> task, size_t batch = 1)
      : task_(std::move(task)), batch_(batch) {}
  absl::Status Expand(absl::Span<const StateView> states, ExpandResult& out) override {
    return task_->Expand(states, out);
  }
  size_t preferred_batch() const override { return batch_; }

 private:
  std::shared_ptr<const sim::WorldTask> task_;
  size_t batch_;
};

// True when `plan` replays from the initial state with Step and ends in a goal state.
inline bool ValidatesByReplay(const sim::WorldTask& task, const std::vector<ActionId>& plan) {
  State s = task.info().initial;
  for (ActionId a : plan) {
    absl::StatusOr<std::optional<State>> next = task.Step(s.view(), a);
    if (!next.ok() || !next->has_value()) return false;
    s = std::move(**next);
  }
  return task.info().IsGoal(s.view());
}

}  // namespace symbolizer::testing_search

#endif  // SYMBOLIZER_TESTS_SEARCH_PDDL_FIXTURE_H_
