// The planner's view of a simulator: compile a task, expand states, step one action, render.
// Implemented in-process by sim::Simulator and remotely by client::RemoteSimulator (gRPC, fanned
// out over replicas). The planner never sees an action model, only this port.
#ifndef SYMBOLIZER_CORE_SUCCESSOR_SIMULATOR_PORT_H_
#define SYMBOLIZER_CORE_SUCCESSOR_SIMULATOR_PORT_H_

#include <memory>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "core/successor/successor_generator.h"
#include "core/task/observation.h"
#include "core/task/task.h"
#include "core/util/call_context.h"

namespace symbolizer {

struct ResetResult {
  TaskInfo info;                           // includes the initial state
  std::optional<Observation> observation;  // when requested: the initial state's view
  // The problem with the :init the world starts from, when the world completes the given :init
  // (viplan-household); empty otherwise. Plans are made for this initial state.
  std::string completed_problem_pddl;
};

// Every call takes the CallContext of the request it serves: its deadline, and the request id a
// remote port sends along.
class SimulatorPort {
 public:
  virtual ~SimulatorPort() = default;
  // Compiles `spec`; with `render`, also returns an observation of the initial state.
  virtual absl::StatusOr<ResetResult> Reset(const TaskSpec& spec, bool render,
                                            const CallContext& call) = 0;
  // A successor generator for `spec` (which must have been Reset). It lives no longer than the
  // port, and stops at `call.deadline`/`cancel` with DEADLINE_EXCEEDED/CANCELLED.
  virtual absl::StatusOr<std::unique_ptr<SuccessorGenerator>> Successors(
      const TaskSpec& spec, const CallContext& call, const CancellationFlag* cancel) = 0;
  // nullopt when the action is not applicable.
  virtual absl::StatusOr<std::optional<State>> Step(const TaskSpec& spec, const State& state,
                                                    ActionId action, const CallContext& call) = 0;
  virtual absl::StatusOr<Observation> Render(const TaskSpec& spec, const State& state,
                                             const CallContext& call) = 0;
  // The domain `world` compiles when a spec's domain is empty (see ListWorlds); "" when it has
  // none. NOT_FOUND for an unknown world.
  virtual absl::StatusOr<std::string> BuiltinDomain(const std::string& world,
                                                    const CallContext& call) = 0;
};

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_SUCCESSOR_SIMULATOR_PORT_H_
