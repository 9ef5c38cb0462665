#include "client/eval/replay.h"

#include <optional>

#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"

namespace symbolizer::eval {

absl::StatusOr<SearchRun> SearchTask(SimulatorPort& simulator, const TaskSpec& spec,
                                     const std::string& engine, const EngineOptions& options,
                                     const SearchControl& control) {
  SYM_ASSIGN_OR_RETURN(ResetResult reset, simulator.Reset(spec, false, control.deadline));
  SYM_ASSIGN_OR_RETURN(std::unique_ptr<SuccessorGenerator> successors,
                       simulator.Successors(spec, control.deadline, control.cancel));
  SYM_ASSIGN_OR_RETURN(SearchResult search,
                       RunSearch(engine, options, reset.info, *successors, control));
  SearchRun run;
  run.outcome = search.outcome;
  run.stats = search.stats;
  if (search.outcome == SearchOutcome::kSolved) {
    for (ActionId id : search.plan) {
      if (id >= reset.info.actions.size()) {
        return absl::InternalError(absl::StrCat("engine ", engine, " returned action id ", id,
                                                " outside the action space"));
      }
      run.plan.push_back(reset.info.actions[id]);
    }
  }
  return run;
}

absl::StatusOr<ReplayResult> ReplayPlan(SimulatorPort& simulator, const TaskSpec& truth,
                                        const std::vector<GroundAction>& plan,
                                        const Deadline& deadline) {
  SYM_ASSIGN_OR_RETURN(ResetResult reset, simulator.Reset(truth, false, deadline));
  const TaskInfo& info = reset.info;
  ReplayResult result;
  State state = info.initial;
  for (size_t i = 0; i < plan.size(); ++i) {
    std::optional<ActionId> id = info.FindAction(plan[i]);
    if (!id) {
      result.failure = absl::StrCat("step ", i + 1, " ", plan[i].ToString(),
                                    " is not an action of the true task");
      return result;
    }
    SYM_ASSIGN_OR_RETURN(std::optional<State> next, simulator.Step(truth, state, *id, deadline));
    if (!next) {
      result.failure = absl::StrCat("step ", i + 1, " ", plan[i].ToString(),
                                    " is not applicable in the true state");
      return result;
    }
    state = std::move(*next);
    ++result.steps_applied;
  }
  result.reached_goal = info.IsGoal(state.view());
  if (!result.reached_goal) {
    result.failure =
        absl::StrCat("after ", plan.size(), " steps ", info.UnsatisfiedGoals(state.view()),
                     " true goal literal(s) do not hold");
  }
  return result;
}

}  // namespace symbolizer::eval
