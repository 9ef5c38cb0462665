// The in-process simulator: a WorldRegistry plus a cache of compiled tasks, behind the
// planner's SimulatorPort. The simulator service serves its RPCs from one of these, and the
// embedded CLI and the tests plan straight through it. Thread-safe.
#ifndef SYMBOLIZER_SIM_SIMULATOR_H_
#define SYMBOLIZER_SIM_SIMULATOR_H_

#include <memory>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "core/successor/simulator_port.h"
#include "sim/world/world.h"

namespace symbolizer::sim {

class Simulator : public SimulatorPort {
 public:
  // Borrows `registry`. Keeps up to `cache_capacity` compiled tasks (least recently used out).
  // Compiling one task may take `max_compile_time` and yield a task within `limits`.
  // `expand_batch` is the states per Expand call its successor generators ask a search for: a
  // planner that runs over this simulator instead of a remote one passes the remote batch size,
  // so both transports expand in the same order and give the same plans.
  explicit Simulator(const WorldRegistry& registry, size_t cache_capacity = 64,
                     TaskLimits limits = {}, absl::Duration max_compile_time = absl::Seconds(60),
                     size_t expand_batch = 1);
  ~Simulator() override;

  const WorldRegistry& registry() const { return registry_; }
  // The compiled task for `spec`, from the cache or freshly compiled. NOT_FOUND for an unknown
  // world, INVALID_ARGUMENT for a spec the world rejects, RESOURCE_EXHAUSTED for a task beyond
  // the limits or one that takes longer than `max_compile_time` to compile, DEADLINE_EXCEEDED or
  // CANCELLED when `stop` says so while compiling.
  absl::StatusOr<std::shared_ptr<const WorldTask>> Task(const TaskSpec& spec,
                                                        const StopToken& stop = {});
  // SimulatorPort, served in process from the cached task. Reset also with a stop token (the
  // simulator service passes the RPC's cancellation too).
  absl::StatusOr<ResetResult> Reset(const TaskSpec& spec, bool render, const StopToken& stop);
  absl::StatusOr<ResetResult> Reset(const TaskSpec& spec, bool render,
                                    const CallContext& call) override;
  // A LocalSuccessorGenerator over the task that asks for `expand_batch` states a call.
  absl::StatusOr<std::unique_ptr<SuccessorGenerator>> Successors(
      const TaskSpec& spec, const CallContext& call, const CancellationFlag* cancel) override;
  // With the world's default RenderOptions.
  absl::StatusOr<Observation> Render(const TaskSpec& spec, const State& state,
                                     const CallContext& call) override;
  // INVALID_ARGUMENT for a state of the wrong size or an action outside the action space.
  absl::StatusOr<std::optional<State>> Step(const TaskSpec& spec, const State& state,
                                            ActionId action, const CallContext& call) override;
  // From the registry.
  absl::StatusOr<std::string> BuiltinDomain(const std::string& world,
                                            const CallContext& call) override;

 private:
  class Cache;
  const WorldRegistry& registry_;
  const TaskLimits limits_;
  const absl::Duration max_compile_time_;
  const size_t expand_batch_;
  std::unique_ptr<Cache> cache_;
};

}  // namespace symbolizer::sim

#endif  // SYMBOLIZER_SIM_SIMULATOR_H_
