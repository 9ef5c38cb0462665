// One closed-loop execution session, transport-free. It plans once (core
// Planner), predicts the state after every step by replaying the plan through
// the SimulatorPort, and then, for every report of what the controller saw:
// grounds it over the session's objects (so names stay stable), compares it
// with the prediction, re-validates the remaining plan by replay from the
// observed state when they diverge, and replans from the observed state when
// the remaining plan no longer reaches the goal. Replans reuse the compiled
// task (only the initial state changes); an observed atom outside the task's
// atom space forces a recompile of the observed problem.
// With MonitorOptions::max_looks > 1 one look is not trusted: the session asks
// for further looks (look_again) until they agree, before the first action too.
//
// Statuses: GOAL_REACHED (the goal holds in the grounded observation), FAILED
// with a reason (replans exhausted, replan budget exhausted, unsolvable from
// the observed state, grounding failed, no first plan), CANCELLED (Stop). A
// non-OK status is a failure of the call: bad input (INVALID_ARGUMENT),
// transport, deadline.
#ifndef SYMBOLIZER_CORE_EXECUTION_SESSION_H_
#define SYMBOLIZER_CORE_EXECUTION_SESSION_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/grounding/grounder.h"
#include "core/planner/planner.h"
#include "core/search/search.h"
#include "core/successor/simulator_port.h"

namespace symbolizer::execution {

enum class AtomScope {
  kAll,       // every atom
  kRelevant,  // the goal's atoms and those the remaining plan's predicted
              // trajectory changes
};

struct MonitorOptions {
  AtomScope compare = AtomScope::kRelevant;
  int max_replans = 10;
  Budget replan_budget;  // per replan
  // Observations in a row from which the goal is unreachable before the session fails; until
  // then the observation is taken for a misreading and the prediction is kept.
  int unreachable_confirmations = 2;
  // Most looks (observations of one state) before the session believes what it sees. A look
  // that matches the prediction is believed at once; otherwise the session asks for another
  // look (SessionUpdate::look_again) until every atom is seen, or not seen, by `look_margin`
  // looks more than the other way, or `max_looks` looks were taken (then the majority decides,
  // a tie goes to the prediction). One misread atom then neither triggers a replan nor fakes
  // the goal. 1: the first look decides.
  int max_looks = 1;
  int look_margin = 2;
};

enum class SessionStatus { kRunning, kGoalReached, kFailed, kCancelled };
const char* SessionStatusName(SessionStatus status);  // "RUNNING", "GOAL_REACHED", ...

struct Divergence {
  std::vector<Atom> missing;     // predicted, not observed
  std::vector<Atom> unexpected;  // observed, not predicted
  bool empty() const { return missing.empty() && unexpected.empty(); }
};

struct ReplanInfo {
  SearchOutcome outcome = SearchOutcome::kUnsolvable;
  SearchStats stats;
  bool recompiled = false;  // the observed state needed a new compiled task
};

// What the session answers, to the opening and to every report.
struct SessionUpdate {
  SessionStatus status = SessionStatus::kRunning;
  std::string reason;
  size_t step = 0;  // the step the next report must name
  std::optional<GroundAction> next_action;
  // The remaining plan (starting with next_action) and the predicted atoms
  // after each of its actions; set when they changed.
  bool plan_changed = false;
  std::vector<GroundAction> plan;
  std::vector<std::vector<Atom>> predicted;
  // Of a report.
  std::vector<Atom> observed;
  Divergence divergence;
  bool replanned = false;
  std::optional<ReplanInfo> replan;
  // The look did not settle what holds: observe the same state again and report it for the
  // same step (next_action is then unset: do not act).
  bool look_again = false;
  int looks = 0;  // looks the decision of this report rests on
  int replans = 0;
  GroundingUsage grounding;
};

// What the controller saw after executing the action of `step`: an observation
// to ground, or measured atoms, or nothing with `action_failed` (the state
// before the action is assumed).
struct StepReport {
  size_t step = 0;
  std::optional<Observation> observation;
  std::optional<std::vector<Atom>> atoms;
  bool action_failed = false;
};

class Session {
 public:
  struct Opened {
    std::unique_ptr<Session> session;
    PlanResult plan;  // the first plan, as Planner::Plan returned it
    SessionUpdate update;
  };
  // Plans `request` within `control` and predicts the trajectory. A first plan
  // that is not SOLVED (or not validated) gives a FAILED update with the search
  // outcome as reason. `simulator` and `grounder` are borrowed and must outlive
  // the session.
  static absl::StatusOr<Opened> Open(SimulatorPort& simulator, Grounder& grounder,
                                     const PlanRequest& request, const MonitorOptions& options,
                                     const SearchControl& control);

  // One report. INVALID_ARGUMENT for a report on another step, nothing seen,
  // malformed atoms, or a session that has ended.
  absl::StatusOr<SessionUpdate> Report(const StepReport& report, const CallContext& call,
                                       const CancellationFlag* cancel);
  // Ends the session as CANCELLED.
  SessionUpdate Stop(const std::string& reason);

  SessionStatus status() const { return status_; }
  int replans() const { return replans_; }
  const std::vector<Object>& objects() const { return objects_; }

 private:
  Session(SimulatorPort& simulator, Grounder& grounder, const PlanRequest& request,
          const MonitorOptions& options);

  absl::StatusOr<std::vector<Atom>> ObservedAtoms(const StepReport& report, const CallContext& call,
                                                  SessionUpdate& update);
  // The atoms of `state` by name, with the static ones (outside the atom space)
  // added, sorted.
  std::vector<Atom> Named(const State& state) const;
  std::vector<Atom> Relevant(const std::vector<Atom>& predicted) const;
  // Before the first action (max_looks > 1 and a start grounded from an observation): the
  // start's grounding is one look; more are asked for until they settle the initial state,
  // which then keeps the first plan or is planned from.
  absl::Status ConfirmStart(std::vector<Atom> observed, const CallContext& call,
                            const CancellationFlag* cancel, SessionUpdate& update);
  // The atoms the looks of this step agree on, or nullopt when another look is needed.
  std::optional<std::vector<Atom>> Vote(const std::vector<Atom>& predicted) const;
  // The update asking for another look at the same state.
  void LookAgain(SessionUpdate& update) const;
  // The state of the current task with exactly the atoms of `observed` that lie in its space.
  State StateOf(const std::vector<Atom>& observed) const;
  // Replays the remaining plan from `state`; true (and the prediction renewed)
  // when it still reaches the goal.
  absl::StatusOr<bool> Revalidate(const State& state, const CallContext& call);
  // Replans from believed_ on the current task; fills update.replan and ends
  // the session when there is no plan.
  // `observed` (may be null): the observed atoms, to compile a task of their own when the
  // current task, compiled from another start, finds the goal unreachable.
  absl::Status Replan(const CallContext& call, const CancellationFlag* cancel,
                      const std::vector<Atom>* observed, SessionUpdate& update);
  // The atoms of `init` outside the current atom space, sorted.
  std::vector<Atom> OutsideAtomSpace(const std::vector<Atom>& init) const;
  // Sets the current task (spec_, info_, statics_) by compiling a problem with
  // `init` as its start.
  absl::Status Compile(const std::vector<Atom>& init, const CallContext& call);
  void Finish(SessionStatus status, std::string reason, SessionUpdate& update);
  void Describe(SessionUpdate& update, bool plan_changed) const;

  SimulatorPort& simulator_;
  Grounder& grounder_;
  const PlanRequest request_;  // world, domain, engine
  const MonitorOptions options_;
  Vocabulary vocabulary_;
  std::vector<Object> objects_;  // the session's objects (no constants)
  std::vector<Atom> goal_;
  // Atoms of the compiled problem's start that lie outside the atom space: the
  // static facts (PDDLGym's action literals, say), part of every observation
  // but never of a packed state.
  std::vector<Atom> statics_;
  std::string problem_name_;
  TaskSpec spec_;
  TaskInfo info_;
  State believed_;                // the state before the next action
  std::vector<ActionId> plan_;    // the remaining plan
  std::vector<State> predicted_;  // after each action of plan_
  size_t step_ = 0;
  int replans_ = 0;
  int unreachable_streak_ = 0;            // reports in a row from which the goal was unreachable
  std::vector<std::vector<Atom>> looks_;  // this step's looks so far, each sorted
  bool confirming_start_ = false;         // see ConfirmStart
  SessionStatus status_ = SessionStatus::kRunning;
};

}  // namespace symbolizer::execution

#endif  // SYMBOLIZER_CORE_EXECUTION_SESSION_H_
