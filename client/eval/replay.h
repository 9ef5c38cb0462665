// Searching a compiled task and replaying a plan in a world, the two halves of every success
// check in the evaluation: a plan counts only when it is replayed step by step in the TRUE task
// (the real initial state, the real goal), never by the search's own goal test on a grounded
// problem.
#ifndef SYMBOLIZER_CLIENT_EVAL_REPLAY_H_
#define SYMBOLIZER_CLIENT_EVAL_REPLAY_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/search/search.h"
#include "core/successor/simulator_port.h"
#include "core/task/task.h"

namespace symbolizer::eval {

struct SearchRun {
  SearchOutcome outcome = SearchOutcome::kUnsolvable;
  std::vector<GroundAction> plan;  // named, when solved
  SearchStats stats;
};

// Compiles `spec` in `simulator` and runs engine `engine` on it. Errors: the spec does not
// compile, or the search could not run.
absl::StatusOr<SearchRun> SearchTask(SimulatorPort& simulator, const TaskSpec& spec,
                                     const std::string& engine, const EngineOptions& options,
                                     const SearchControl& control);

struct ReplayResult {
  bool reached_goal = false;
  int steps_applied = 0;
  std::string failure;  // why not, for reports ("step 2 (stack a b) is not applicable")
};

// Replays `plan` from the initial state of `truth` (compiled in `simulator`) and tests the
// goal of `truth`. An action outside the true action space or not applicable is a failure (an
// outcome, not an error); errors are for a spec that does not compile or a simulator failure.
absl::StatusOr<ReplayResult> ReplayPlan(SimulatorPort& simulator, const TaskSpec& truth,
                                        const std::vector<GroundAction>& plan,
                                        const Deadline& deadline);

}  // namespace symbolizer::eval

#endif  // SYMBOLIZER_CLIENT_EVAL_REPLAY_H_
