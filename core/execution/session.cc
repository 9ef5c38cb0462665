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
bool IsCallError(const absl::Status& status) {
  return absl::IsDeadlineExceeded(status) || absl::IsCancelled(status);
}

// `atoms` without duplicates, sorted: how states are compared by name.
std::vector<Atom> Sorted(std::vector<Atom> atoms) {
  std::sort(atoms.begin(), atoms.end());
  atoms.erase(std::unique(atoms.begin(), atoms.end()), atoms.end());
  return atoms;
}

}  // namespace

const char* SessionStatusName(SessionStatus status) {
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

Session::Session(SimulatorPort& simulator, Grounder& grounder, const PlanRequest& request,
                 const MonitorOptions& options)
    : simulator_(simulator), grounder_(grounder), request_(request), options_(options) {}

absl::StatusOr<Session::Opened> Session::Open(SimulatorPort& simulator, Grounder& grounder,
                                              const PlanRequest& request,
                                              const MonitorOptions& options,
                                              const SearchControl& control) {
  if (options.max_replans < 0) return absl::InvalidArgumentError("max_replans is negative");
  Opened opened;
  Planner planner(simulator, grounder);
  SYM_ASSIGN_OR_RETURN(opened.plan, planner.Plan(request, control));
  const PlanResult& first = opened.plan;
  opened.session = std::unique_ptr<Session>(new Session(simulator, grounder, request, options));
  Session& s = *opened.session;
  SessionUpdate& update = opened.update;
  update.grounding = first.grounding;
  if (first.outcome == SearchOutcome::kCancelled) {
    s.Finish(SessionStatus::kCancelled, "cancelled while planning", update);
    return opened;
  }
  // A start grounded from one look is confirmed by more before the first action; then even a
  // start that looked unsolvable may be a misreading.
  s.confirming_start_ = options.max_looks > 1 &&
                        (request.observation.has_value() ||
                         (request.ground_observation && !request.problem_pddl.empty())) &&
                        !first.problem_pddl.empty();
  const bool unsolvable =
      first.outcome == SearchOutcome::kUnsolvable || first.outcome == SearchOutcome::kIncomplete;
  if (first.outcome != SearchOutcome::kSolved && !(s.confirming_start_ && unsolvable)) {
    s.Finish(SessionStatus::kFailed,
             absl::StrCat("no first plan: ", SearchOutcomeName(first.outcome)), update);
    return opened;
  }
  s.objects_ = first.objects;
  s.goal_ = first.goal;
  s.spec_ =
      TaskSpec{request.world, request.domain_pddl, first.problem_pddl, request.world_options_json};
  SYM_ASSIGN_OR_RETURN(ResetResult compiled, simulator.Reset(s.spec_, false, control.call()));
  s.info_ = std::move(compiled.info);
  s.vocabulary_ = s.info_.vocabulary;
  s.problem_name_ = s.info_.problem_name.empty() ? "observed" : s.info_.problem_name;
  s.believed_ = s.info_.initial;
  s.statics_ = s.OutsideAtomSpace(first.init);
  if (!s.confirming_start_ && s.info_.IsGoal(s.believed_.view())) {
    s.Finish(SessionStatus::kGoalReached, "", update);
    return opened;
  }
  for (const GroundAction& action : first.plan) {
    std::optional<ActionId> id = s.info_.FindAction(action);
    if (!id) return absl::InternalError(absl::StrCat(action.ToString(), " left the action space"));
    s.plan_.push_back(*id);
  }
  bool valid = false;
  if (!s.plan_.empty() || !s.confirming_start_) {
    SYM_ASSIGN_OR_RETURN(valid, s.Revalidate(s.believed_, control.call()));
  }
  if (s.confirming_start_) {
    if (!valid) s.plan_.clear();
    s.looks_.push_back(s.Named(s.believed_));
    s.LookAgain(update);
    return opened;
  }
  if (!valid) {
    s.Finish(SessionStatus::kFailed, "the first plan does not reach the goal in the simulator",
             update);
    return opened;
  }
  s.Describe(update, /*plan_changed=*/true);
  return opened;
}

absl::StatusOr<std::vector<Atom>> Session::ObservedAtoms(const StepReport& report,
                                                         const CallContext& call,
                                                         SessionUpdate& update) {
  if (report.observation) {
    absl::StatusOr<GroundedState> grounded =
        grounder_.GroundAtoms(vocabulary_, *report.observation, objects_, call);
    if (!grounded.ok()) return grounded.status();
    update.grounding += grounded->usage;
    return Sorted(std::move(grounded->atoms));
  }
  if (report.atoms) {
    for (const Atom& a : *report.atoms) {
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

std::vector<Atom> Session::Named(const State& state) const {
  std::vector<Atom> atoms = info_.AtomsOf(state.view());
  atoms.insert(atoms.end(), statics_.begin(), statics_.end());
  return Sorted(std::move(atoms));
}

std::vector<Atom> Session::OutsideAtomSpace(const std::vector<Atom>& init) const {
  std::vector<Atom> outside;
  for (const Atom& a : init) {
    if (!info_.FindAtom(a)) outside.push_back(a);
  }
  return Sorted(std::move(outside));
}

std::vector<Atom> Session::Relevant(const std::vector<Atom>& predicted) const {
  std::vector<Atom> relevant;
  for (const Atom& literal : goal_) relevant.push_back(literal.Positive());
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

absl::Status Session::ConfirmStart(std::vector<Atom> observed, const CallContext& call,
                                   const CancellationFlag* cancel, SessionUpdate& update) {
  const std::vector<Atom> first = looks_.front();
  looks_.push_back(std::move(observed));
  std::optional<std::vector<Atom>> agreed = Vote(first);
  if (!agreed) {
    LookAgain(update);
    return absl::OkStatus();
  }
  update.looks = static_cast<int>(looks_.size());
  looks_.clear();
  confirming_start_ = false;
  update.observed = *agreed;
  if (GoalHolds(goal_, *agreed)) {
    Finish(SessionStatus::kGoalReached, "", update);
    return absl::OkStatus();
  }
  const bool confirmed = *agreed == first;
  if (!confirmed) {
    // The first look was misread, and the task compiled from it may be too (its atom and
    // action spaces follow from its start): the start is compiled from what the looks agree on.
    SYM_RETURN_IF_ERROR(Compile(*agreed, call));
    plan_.clear();
  }
  bool valid = false;
  if (!plan_.empty()) {
    SYM_ASSIGN_OR_RETURN(valid, Revalidate(believed_, call));
  }
  if (!valid) {
    SYM_RETURN_IF_ERROR(Replan(call, cancel, /*observed=*/nullptr, update));
    if (status_ == SessionStatus::kRunning && unreachable_streak_ > 0) {
      Finish(
          SessionStatus::kFailed,
          absl::StrCat("the goal is unreachable from the start ", update.looks, " looks agree on"),
          update);
    }
  }
  update.replans = replans_;
  if (status_ == SessionStatus::kRunning) Describe(update, /*plan_changed=*/!confirmed || !valid);
  return absl::OkStatus();
}

void Session::LookAgain(SessionUpdate& update) const {
  Describe(update, /*plan_changed=*/update.plan_changed || confirming_start_);
  update.next_action.reset();
  update.look_again = true;
  update.looks = static_cast<int>(looks_.size());
}

State Session::StateOf(const std::vector<Atom>& observed) const {
  State state(info_.atoms.size());
  for (const Atom& a : observed) {
    if (std::optional<AtomId> id = info_.FindAtom(a)) state.Set(*id);
  }
  return state;
}

std::optional<std::vector<Atom>> Session::Vote(const std::vector<Atom>& predicted) const {
  if (looks_.size() == 1 && looks_.front() == predicted) return predicted;
  std::vector<Atom> candidates = predicted;
  for (const std::vector<Atom>& look : looks_) {
    candidates.insert(candidates.end(), look.begin(), look.end());
  }
  candidates = Sorted(std::move(candidates));
  const int n = static_cast<int>(looks_.size());
  const bool last = n >= options_.max_looks;
  std::vector<Atom> agreed;
  for (const Atom& a : candidates) {
    int seen = 0;
    for (const std::vector<Atom>& look : looks_) {
      seen += std::binary_search(look.begin(), look.end(), a) ? 1 : 0;
    }
    const int margin = seen - (n - seen);
    if (!last && std::abs(margin) < options_.look_margin) return std::nullopt;
    if (margin > 0 || (margin == 0 && std::binary_search(predicted.begin(), predicted.end(), a))) {
      agreed.push_back(a);
    }
  }
  return agreed;
}

absl::StatusOr<bool> Session::Revalidate(const State& state, const CallContext& call) {
  SYM_ASSIGN_OR_RETURN(Replay replay, ReplayPlan(simulator_, spec_, info_, state, plan_, call));
  if (!replay.reaches_goal) return false;
  predicted_ = std::move(replay.states);
  return true;
}

absl::Status Session::Compile(const std::vector<Atom>& init, const CallContext& call) {
  spec_.problem_pddl =
      pddl::WriteProblem(vocabulary_.domain_name, problem_name_, objects_, init, goal_);
  SYM_ASSIGN_OR_RETURN(ResetResult compiled, simulator_.Reset(spec_, false, call));
  info_ = std::move(compiled.info);
  believed_ = info_.initial;
  statics_ = OutsideAtomSpace(init);
  return absl::OkStatus();
}

absl::Status Session::Replan(const CallContext& call, const CancellationFlag* cancel,
                             const std::vector<Atom>* observed, SessionUpdate& update) {
  if (replans_ >= options_.max_replans) {
    Finish(SessionStatus::kFailed,
           absl::StrCat("the remaining plan no longer reaches the goal and the limit of ",
                        options_.max_replans, " replans is reached"),
           update);
    return absl::OkStatus();
  }
  ++replans_;
  update.replanned = true;
  SearchControl control;
  control.budget = options_.replan_budget;
  control.deadline = call.deadline;
  control.request_id = call.request_id;
  control.cancel = cancel;
  auto search_from_believed = [&]() -> absl::StatusOr<SearchResult> {
    TaskInfo from_observed = info_;
    from_observed.initial = believed_;
    SYM_ASSIGN_OR_RETURN(std::unique_ptr<SuccessorGenerator> successors,
                         simulator_.Successors(spec_, call, cancel));
    return RunSearch(request_.engine, request_.engine_options, from_observed, *successors,
                     LeavingTimeToAnswer(control));
  };
  SYM_ASSIGN_OR_RETURN(SearchResult search, search_from_believed());
  ReplanInfo& info = update.replan.emplace();
  const bool unsolvable =
      search.outcome == SearchOutcome::kUnsolvable || search.outcome == SearchOutcome::kIncomplete;
  if (unsolvable && observed != nullptr) {
    // The task was compiled from another start, and its atom and action spaces follow from
    // that start: "unreachable" is believed only on the task of the observed state itself.
    SYM_RETURN_IF_ERROR(Compile(*observed, call));
    info.recompiled = true;
    SearchStats first = search.stats;
    SYM_ASSIGN_OR_RETURN(search, search_from_believed());
    search.stats.search_seconds += first.search_seconds;
    search.stats.expanded += first.expanded;
  }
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
  SYM_ASSIGN_OR_RETURN(bool valid, Revalidate(believed_, call));
  if (!valid) {
    Finish(SessionStatus::kFailed, "the new plan does not reach the goal in the simulator", update);
  }
  return absl::OkStatus();
}

absl::StatusOr<SessionUpdate> Session::Report(const StepReport& report, const CallContext& call,
                                              const CancellationFlag* cancel) {
  if (status_ != SessionStatus::kRunning) {
    return absl::InvalidArgumentError(
        absl::StrCat("the session has ended (", SessionStatusName(status_), ")"));
  }
  if (report.step != step_) {
    return absl::InvalidArgumentError(
        absl::StrCat("report for step ", report.step, ", but step ", step_, " was asked for"));
  }
  SessionUpdate update;
  absl::StatusOr<std::vector<Atom>> observed = ObservedAtoms(report, call, update);
  if (!observed.ok()) {
    if (IsCallError(observed.status()) || !report.observation) return observed.status();
    Finish(SessionStatus::kFailed, absl::StrCat("grounding failed: ", observed.status().message()),
           update);
    return update;
  }
  if (confirming_start_) {
    SYM_RETURN_IF_ERROR(ConfirmStart(std::move(*observed), call, cancel, update));
    return update;
  }
  const std::vector<Atom> predicted = Named(predicted_.front());
  if (report.observation && options_.max_looks > 1) {
    looks_.push_back(*observed);
    std::optional<std::vector<Atom>> agreed = Vote(predicted);
    if (!agreed) {
      LookAgain(update);
      return update;
    }
    *observed = std::move(*agreed);
  }
  update.looks = std::max<int>(1, static_cast<int>(looks_.size()));
  looks_.clear();
  ++step_;
  update.observed = *observed;

  // The prediction for this step, and what the comparison looks at.
  const State predicted_state = std::move(predicted_.front());
  const std::vector<Atom> scope =
      options_.compare == AtomScope::kAll ? std::vector<Atom>{} : Relevant(predicted);
  auto in_scope = [&](const Atom& a) {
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
    believed_ = StateOf(*observed);
    recompiled = OutsideAtomSpace(*observed) != statics_;
  }
  if (update.divergence.empty()) {
    unreachable_streak_ = 0;  // "in a row": this observation is fine
    Describe(update, /*plan_changed=*/false);
    return update;
  }

  // The remaining plan, replayed from the observed state, decides whether to
  // replan.
  bool replayable = true;
  if (recompiled) {
    std::vector<GroundAction> names;
    for (ActionId id : plan_) names.push_back(info_.actions[id]);
    SYM_RETURN_IF_ERROR(Compile(*observed, call));
    plan_.clear();
    for (const GroundAction& action : names) {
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
    SYM_ASSIGN_OR_RETURN(still_valid, Revalidate(believed_, call));
  }
  if (still_valid) {
    unreachable_streak_ = 0;
  } else {
    // Kept in case the observation is taken for a misreading (see Replan).
    const TaskSpec spec = spec_;
    const TaskInfo info = info_;
    const std::vector<Atom> statics = statics_;
    const std::vector<ActionId> plan = plan_;
    const std::vector<State> predicted = predicted_;
    SYM_RETURN_IF_ERROR(Replan(call, cancel, recompiled ? nullptr : &*observed, update));
    if (update.replan) update.replan->recompiled |= recompiled;
    if (status_ == SessionStatus::kRunning && unreachable_streak_ > 0) {
      spec_ = spec;
      info_ = info;
      statics_ = statics;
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

SessionUpdate Session::Stop(const std::string& reason) {
  SessionUpdate update;
  if (status_ == SessionStatus::kRunning) {
    Finish(SessionStatus::kCancelled, reason.empty() ? "stopped by the client" : reason, update);
  } else {
    update.status = status_;
    update.step = step_;
  }
  return update;
}

void Session::Finish(SessionStatus status, std::string reason, SessionUpdate& update) {
  status_ = status;
  update.status = status;
  update.reason = std::move(reason);
  update.step = step_;
  update.next_action.reset();
  update.replans = replans_;
}

void Session::Describe(SessionUpdate& update, bool plan_changed) const {
  update.status = status_;
  update.step = step_;
  update.replans = replans_;
  if (!plan_.empty()) update.next_action = info_.actions[plan_.front()];
  update.plan_changed = plan_changed;
  if (!plan_changed) return;
  update.plan.clear();
  update.predicted.clear();
  for (ActionId id : plan_) update.plan.push_back(info_.actions[id]);
  for (const State& s : predicted_) update.predicted.push_back(Named(s));
}

}  // namespace symbolizer::execution
