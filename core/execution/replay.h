// Plans replayed in the simulator: the predicted trajectory of a plan, whether
// it reaches a goal from a state, and the first step that fails. The simulator
// is the only action model, so every "is this plan still good?" question is
// answered by Step, never guessed.
#ifndef SYMBOLIZER_CORE_EXECUTION_REPLAY_H_
#define SYMBOLIZER_CORE_EXECUTION_REPLAY_H_

#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/successor/simulator_port.h"
#include "core/task/atom.h"
#include "core/task/task.h"

namespace symbolizer::execution {

// True when every literal holds in `atoms` (positive ones present, negated ones
// absent).
bool GoalHolds(const std::vector<Atom>& goal, const std::vector<Atom>& atoms);
// The literals of `goal` that do not hold in `atoms`.
std::vector<Atom> UnsatisfiedGoal(const std::vector<Atom>& goal, const std::vector<Atom>& atoms);

struct Replay {
  std::vector<State> states;          // after each applied step
  std::optional<size_t> failed_step;  // the first step that was not applicable
  bool reaches_goal = false;          // every step applied and the task's goal holds at the end
};

// Steps `plan` (ids of the task's action space) from `start`, stopping at the
// first step that is not applicable. A non-OK status only for transport
// failures or malformed input.
absl::StatusOr<Replay> ReplayPlan(SimulatorPort& simulator, const TaskSpec& spec,
                                  const TaskInfo& info, const State& start,
                                  const std::vector<ActionId>& plan, const CallContext& call);

// What the Validate RPC asks: a start (a PDDL problem's init, or objects +
// atoms), an optional goal (default: the problem's), and a plan by name.
struct ValidateQuery {
  std::string world = "pddl";
  std::string world_options_json;
  std::string domain_pddl;
  std::string problem_pddl;     // either this ...
  std::vector<Object> objects;  // ... or objects + init
  std::vector<Atom> init;
  std::vector<Atom> goal;  // required with a symbolic start
  std::vector<GroundAction> plan;
};

struct Validation {
  bool reaches_goal = false;
  size_t steps_applied = 0;
  bool step_failed = false;
  std::string reason;  // empty when the goal is reached
  std::vector<std::vector<Atom>> trajectory;
  std::vector<Atom> unsatisfied_goal;
};

// Compiles the start in the simulator and replays the plan. INVALID_ARGUMENT
// for a query without a start, a symbolic start without domain or goal, bad
// PDDL or atoms.
absl::StatusOr<Validation> Validate(SimulatorPort& simulator, const ValidateQuery& query,
                                    const CallContext& call);

}  // namespace symbolizer::execution

#endif  // SYMBOLIZER_CORE_EXECUTION_REPLAY_H_
