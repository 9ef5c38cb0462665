#include "core/execution/session.h"

#include <algorithm>
#include <utility>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"
#include "core/execution/replay.h"
#include "core/pddl/writer.h"
#include "core/util/status_macros.h"

namespace symbolizer::execution {
namespace {

// Errors of the call itself; any other grounding error ends the session as an
// outcome.
bool IsCallError(const absl::Status &status) {
  return absl::IsDeadlineExceeded(status) || absl::IsCancelled(status);
}

// `atoms` without duplicates, sorted: how states are compared by name.
std::vector<Atom> Sorted(std::vector<Atom> atoms) {
  std::sort(atoms.begin(), atoms.end());
  atoms.erase(std::unique(atoms.begin(), atoms.end()), atoms.end());
  return atoms;
}

}  // namespace

const char *SessionStatusName(SessionStatus status) {
  switch (status) {
    case SessionStatus::kRunning:
      return "RUNNING";
    case SessionStatus::kGoalReached:
      return "GOAL_REACHED";
    case SessionStatus::kFailed:
      return "FAILED";
    case SessionStatus::kCancelled:
      return "CANCELLED";
  }
  return "UNKNOWN";
}

Session::Session(SimulatorPort &simulator, Grounder &grounder, const PlanRequest &request,
                 const MonitorOptions &options)
    : simulator_(simulator), grounder_(grounder), request_(request), options_(options) {}

absl::StatusOr<Session::Opened> Session::Open(SimulatorPort &simulator, Grounder &grounder,
                                              const PlanRequest &request,
                                              const MonitorOptions &options,
                                              const SearchControl &control) {
  if (options.max_replans < 0) return absl::InvalidArgumentError("max_replans is negative");
  Opened opened;
  Planner planner(simulator, grounder);
  SYM_ASSIGN_OR_RETURN(opened.plan, planner.Plan(request, control));
  const PlanResult &first = opened.plan;
  opened.session = std::unique_ptr<Session>(new Session(simulator, grounder, request, options));
  Session &s = *opened.session;
  SessionUpdate &update = opened.update;
  update.grounding = first.grounding;
  if (first.outcome == SearchOutcome::kCancelled) {
    s.Finish(SessionStatus::kCancelled, "cancelled while planning", update);
    return opened;
  }
  if (first.outcome != SearchOutcome::kSolved) {
    s.Finish(SessionStatus::kFailed,
             absl::StrCat("no first plan: ", SearchOutcomeName(first.outcome)), update);
    return opened;
  }
  s.objects_ = first.objects;
  s.goal_ = first.goal;
  s.spec_ =
      TaskSpec{request.world, request.domain_pddl, first.problem_pddl, request.world_options_json};
  SYM_ASSIGN_OR_RETURN(ResetResult compiled, simulator.Reset(s.spec_, false, control.deadline));
  s.info_ = std::move(compiled.info);
  s.vocabulary_ = s.info_.vocabulary;
  s.problem_name_ = s.info_.problem_name.empty() ? "observed" : s.info_.problem_name;
  s.believed_ = s.info_.initial;
  s.statics_ = s.OutsideAtomSpace(first.init);
  if (s.info_.IsGoal(s.believed_.view())) {
    s.Finish(SessionStatus::kGoalReached, "", update);
    return opened;
  }
  for (const GroundAction &action : first.plan) {
    std::optional<ActionId> id = s.info_.FindAction(action);
    if (!id) return absl::InternalError(absl::StrCat(action.ToString(), " left the action space"));
    s.plan_.push_back(*id);
  }
  SYM_ASSIGN_OR_RETURN(bool valid, s.Revalidate(s.believed_, control.deadline));
  if (!valid) {
    s.Finish(SessionStatus::kFailed, "the first plan does not reach the goal in the simulator",
             update);
    return opened;
  }
  s.Describe(update, /*plan_changed=*/true);
  return opened;
}

absl::StatusOr<std::vector<Atom>> Session::ObservedAtoms(const StepReport &report,
                                                         const Deadline &deadline,
                                                         SessionUpdate &update) {
  if (report.observation) {
    absl::StatusOr<GroundedState> grounded =
        grounder_.GroundAtoms(vocabulary_, *report.observation, objects_, deadline);
    if (!grounded.ok()) return grounded.status();
    update.grounding += grounded->usage;
    return Sorted(std::move(grounded->atoms));
  }
  if (report.atoms) {
    for (const Atom &a : *report.atoms) {
      if (a.negated) {
        return absl::InvalidArgumentError(
            absl::StrCat("observed atom ", a.ToString(), " is negated; a state lists what holds"));
      }
      absl::Status ok = vocabulary_.CheckAtom(a, objects_);
      if (!ok.ok()) {
        return absl::InvalidArgumentError(absl::StrCat("observed state: ", ok.message()));
      }
    }
    return Sorted(*report.atoms);
  }
  if (report.action_failed) return Named(believed_);
  return absl::InvalidArgumentError(
      "a report needs an observation, a symbolic state or action_failed");
}

std::vector<Atom> Session::Named(const State &state) const {
  std::vector<Atom> atoms = info_.AtomsOf(state.view());
  atoms.insert(atoms.end(), statics_.begin(), statics_.end());
  return Sorted(std::move(atoms));
}

std::vector<Atom> Session::OutsideAtomSpace(const std::vector<Atom> &init) const {
  std::vector<Atom> outside;
  for (const Atom &a : init) {
    if (!info_.FindAtom(a)) outside.push_back(a);
  }
  return Sorted(std::move(outside));
}

std::vector<Atom> Session::Relevant(const std::vector<Atom> &predicted) const {
  std::vector<Atom> relevant;
  for (const Atom &literal : goal_) relevant.push_back(literal.Positive());
  // Atoms the remaining plan changes: those that differ between consecutive
  // predicted states.
  std::vector<Atom> before = predicted;
  for (size_t i = 1; i < predicted_.size(); ++i) {
    std::vector<Atom> after = Named(predicted_[i]);
    std::set_symmetric_difference(before.begin(), before.end(), after.begin(), after.end(),
                                  std::back_inserter(relevant));
    before = std::move(after);
  }
  return Sorted(std::move(relevant));
}

absl::StatusOr<bool> Session::Revalidate(const State &state, const Deadline &deadline) {
  SYM_ASSIGN_OR_RETURN(Replay replay, ReplayPlan(simulator_, spec_, info_, state, plan_, deadline));
  if (!replay.reaches_goal) return false;
  predicted_ = std::move(replay.states);
  return true;
}

absl::Status Session::Compile(const std::vector<Atom> &init, const Deadline &deadline) {
  spec_.problem_pddl =
      pddl::WriteProblem(vocabulary_.domain_name, problem_name_, objects_, init, goal_);
  SYM_ASSIGN_OR_RETURN(ResetResult compiled, simulator_.Reset(spec_, false, deadline));
  info_ = std::move(compiled.info);
  believed_ = info_.initial;
  statics_ = OutsideAtomSpace(init);
  return absl::OkStatus();
}

absl::Status Session::Replan(const Deadline &deadline, const CancellationFlag *cancel,
                             SessionUpdate &update) {
  if (replans_ >= options_.max_replans) {
    Finish(SessionStatus::kFailed,
           absl::StrCat("the remaining plan no longer reaches the goal and the limit of ",
                        options_.max_replans, " replans is reached"),
           update);
    return absl::OkStatus();
  }
  ++replans_;
  update.replanned = true;
  TaskInfo from_observed = info_;
  from_observed.initial = believed_;
  SearchControl control;
  control.budget = options_.replan_budget;
  control.deadline = deadline;
  control.cancel = cancel;
  SYM_ASSIGN_OR_RETURN(std::unique_ptr<SuccessorGenerator> successors,
                       simulator_.Successors(spec_, deadline, cancel));
  SYM_ASSIGN_OR_RETURN(SearchResult search, RunSearch(request_.engine, request_.engine_options,
                                                      from_observed, *successors, control));
  ReplanInfo &info = update.replan.emplace();
  info.outcome = search.outcome;
  info.stats = search.stats;
  switch (search.outcome) {
    case SearchOutcome::kSolved:
      break;
    case SearchOutcome::kCancelled:
      Finish(SessionStatus::kCancelled, "cancelled while replanning", update);
      return absl::OkStatus();
    case SearchOutcome::kBudgetExhausted:
    case SearchOutcome::kTimeLimit:
      Finish(SessionStatus::kFailed,
             absl::StrCat("replan budget exhausted (", SearchOutcomeName(search.outcome), ")"),
             update);
      return absl::OkStatus();
    case SearchOutcome::kUnsolvable:
    case SearchOutcome::kIncomplete:
      if (++unreachable_streak_ < options_.unreachable_confirmations) {
        return absl::OkStatus();  // the caller keeps the prediction
      }
      Finish(SessionStatus::kFailed,
             absl::StrCat("the goal is unreachable from the observed state (",
                          SearchOutcomeName(search.outcome), ")"),
             update);
      return absl::OkStatus();
  }
  unreachable_streak_ = 0;
  plan_ = std::move(search.plan);
  SYM_ASSIGN_OR_RETURN(bool valid, Revalidate(believed_, deadline));
  if (!valid) {
    Finish(SessionStatus::kFailed, "the new plan does not reach the goal in the simulator", update);
  }
  return absl::OkStatus();
}

absl::StatusOr<SessionUpdate> Session::Report(const StepReport &report, const Deadline &deadline,
                                              const CancellationFlag *cancel) {
  if (status_ != SessionStatus::kRunning) {
    return absl::InvalidArgumentError(
        absl::StrCat("the session has ended (", SessionStatusName(status_), ")"));
  }
  if (report.step != step_) {
    return absl::InvalidArgumentError(
        absl::StrCat("report for step ", report.step, ", but step ", step_, " was asked for"));
  }
  SessionUpdate update;
  absl::StatusOr<std::vector<Atom>> observed = ObservedAtoms(report, deadline, update);
  if (!observed.ok()) {
    if (IsCallError(observed.status()) || !report.observation) return observed.status();
    Finish(SessionStatus::kFailed, absl::StrCat("grounding failed: ", observed.status().message()),
           update);
    return update;
  }
  ++step_;
  update.observed = *observed;

  // The prediction for this step, and what the comparison looks at.
  const State predicted_state = std::move(predicted_.front());
  const std::vector<Atom> predicted = Named(predicted_state);
  const std::vector<Atom> scope =
      options_.compare == AtomScope::kAll ? std::vector<Atom>{} : Relevant(predicted);
  auto in_scope = [&](const Atom &a) {
    return options_.compare == AtomScope::kAll || std::binary_search(scope.begin(), scope.end(), a);
  };
  std::vector<Atom> missing, unexpected;
  std::set_difference(predicted.begin(), predicted.end(), observed->begin(), observed->end(),
                      std::back_inserter(missing));
  std::set_difference(observed->begin(), observed->end(), predicted.begin(), predicted.end(),
                      std::back_inserter(unexpected));
  std::copy_if(missing.begin(), missing.end(), std::back_inserter(update.divergence.missing),
               in_scope);
  std::copy_if(unexpected.begin(), unexpected.end(),
               std::back_inserter(update.divergence.unexpected), in_scope);
  plan_.erase(plan_.begin());
  predicted_.erase(predicted_.begin());

  if (GoalHolds(goal_, *observed)) {
    Finish(SessionStatus::kGoalReached, "", update);
    return update;
  }

  // The believed state: the prediction (with its snapshot) when it matches,
  // else the observed atoms (a physics world lays them out canonically).
  // Observed atoms outside the atom space other than the known static ones
  // cannot be a state of this task: the observed problem is compiled anew.
  bool recompiled = false;
  if (missing.empty() && unexpected.empty()) {
    believed_ = predicted_state;
  } else {
    State state(info_.atoms.size());
    for (const Atom &a : *observed) {
      if (std::optional<AtomId> id = info_.FindAtom(a)) state.Set(*id);
    }
    believed_ = std::move(state);
    recompiled = OutsideAtomSpace(*observed) != statics_;
  }
  if (update.divergence.empty()) {
    Describe(update, /*plan_changed=*/false);
    return update;
  }

  // The remaining plan, replayed from the observed state, decides whether to
  // replan.
  bool replayable = true;
  if (recompiled) {
    std::vector<GroundAction> names;
    for (ActionId id : plan_) names.push_back(info_.actions[id]);
    SYM_RETURN_IF_ERROR(Compile(*observed, deadline));
    plan_.clear();
    for (const GroundAction &action : names) {
      std::optional<ActionId> id = info_.FindAction(action);
      if (!id) {
        replayable = false;
        break;
      }
      plan_.push_back(*id);
    }
  }
  bool still_valid = false;
  if (replayable) {
    SYM_ASSIGN_OR_RETURN(still_valid, Revalidate(believed_, deadline));
  }
  if (still_valid) {
    unreachable_streak_ = 0;
  } else {
    // Kept in case the observation is taken for a misreading (see Replan).
    const TaskSpec spec = spec_;
    const TaskInfo info = info_;
    const std::vector<ActionId> plan = plan_;
    const std::vector<State> predicted = predicted_;
    SYM_RETURN_IF_ERROR(Replan(deadline, cancel, update));
    if (update.replan) update.replan->recompiled = recompiled;
    if (status_ == SessionStatus::kRunning && unreachable_streak_ > 0) {
      spec_ = spec;
      info_ = info;
      plan_ = plan;
      predicted_ = predicted;
      believed_ = predicted_state;
      update.replanned = false;
      update.reason = "the goal looked unreachable from the observed state; kept the prediction";
      // Nothing is left to execute: the prediction cannot be kept.
      if (plan_.empty()) {
        Finish(SessionStatus::kFailed,
               "the plan is done, the goal is not observed and is unreachable from what is",
               update);
      }
    }
  }
  update.replans = replans_;
  if (status_ == SessionStatus::kRunning) Describe(update, /*plan_changed=*/true);
  return update;
}

SessionUpdate Session::Stop(const std::string &reason) {
  SessionUpdate update;
  if (status_ == SessionStatus::kRunning) {
    Finish(SessionStatus::kCancelled, reason.empty() ? "stopped by the client" : reason, update);
  } else {
    update.status = status_;
    update.step = step_;
  }
  return update;
}

void Session::Finish(SessionStatus status, std::string reason, SessionUpdate &update) {
  status_ = status;
  update.status = status;
  update.reason = std::move(reason);
  update.step = step_;
  update.next_action.reset();
  update.replans = replans_;
}

void Session::Describe(SessionUpdate &update, bool plan_changed) const {
  update.status = status_;
  update.step = step_;
  update.replans = replans_;
  if (!plan_.empty()) update.next_action = info_.actions[plan_.front()];
  update.plan_changed = plan_changed;
  if (!plan_changed) return;
  update.plan.clear();
  update.predicted.clear();
  for (ActionId id : plan_) update.plan.push_back(info_.actions[id]);
  for (const State &s : predicted_) update.predicted.push_back(Named(s));
}

}  // namespace symbolizer::execution
