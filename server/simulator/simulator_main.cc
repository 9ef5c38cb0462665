// symbolizer-sim: the SimulatorService over every world this build has.
#include <cstdint>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "core/util/build_info.h"
#include "server/common/main_util.h"
#include "server/simulator/simulator_service.h"
#include "sim/simulator.h"

ABSL_FLAG(int, cache_capacity, 64, "compiled tasks kept in memory (least recently used out)");
// Resource limits (docs/limits.md): defaults from SimulatorLimits and TaskLimits.
ABSL_FLAG(uint32_t, max_expand_states, symbolizer::server::SimulatorLimits{}.max_expand_states,
          "parent states one Expand call may send");
ABSL_FLAG(uint64_t, max_expand_successors,
          symbolizer::server::SimulatorLimits{}.max_expand_successors,
          "successors one Expand reply may carry");
ABSL_FLAG(uint64_t, max_expand_reply_bytes,
          symbolizer::server::SimulatorLimits{}.max_expand_reply_bytes,
          "bytes one Expand reply may have");
ABSL_FLAG(int, max_queued_calls, symbolizer::server::SimulatorLimits{}.max_queued_calls,
          "calls that may wait for a worker (beyond them: RESOURCE_EXHAUSTED)");
ABSL_FLAG(int, workers, 0,
          "threads for the calls that do not run on gRPC's own (0: one per core; set it to the "
          "container's CPU limit)");
ABSL_FLAG(uint64_t, max_spec_bytes, symbolizer::server::SimulatorLimits{}.max_spec_bytes,
          "bytes of a task spec's domain, problem and options together");
ABSL_FLAG(uint64_t, max_task_objects, symbolizer::TaskLimits{}.max_objects,
          "objects (and constants) of one task; 0: no limit");
ABSL_FLAG(uint64_t, max_task_atoms, symbolizer::TaskLimits{}.max_atoms,
          "atoms in one task's atom space; 0: no limit");
ABSL_FLAG(uint64_t, max_task_actions, symbolizer::TaskLimits{}.max_actions,
          "ground actions of one task; 0: no limit");
ABSL_FLAG(double, max_compile_seconds, 60, "longest one task may take to compile");

int main(int argc, char** argv) {
  using namespace symbolizer;
  server::ServerRunner::BlockShutdownSignals();
  SetVersionFlagText("symbolizer-sim");
  absl::SetProgramUsageMessage("symbolizer-sim --listen HOST:PORT: the simulator service");
  absl::ParseCommandLine(argc, argv);
  sim::WorldRegistry registry;
  sim::RegisterBuiltinWorlds(registry);
  const int capacity = absl::GetFlag(FLAGS_cache_capacity);
  const size_t cache = static_cast<size_t>(capacity < 1 ? 1 : capacity);
  TaskLimits task_limits;
  task_limits.max_objects = absl::GetFlag(FLAGS_max_task_objects);
  task_limits.max_atoms = absl::GetFlag(FLAGS_max_task_atoms);
  task_limits.max_actions = absl::GetFlag(FLAGS_max_task_actions);
  sim::Simulator simulator(registry, cache, task_limits,
                           absl::Seconds(absl::GetFlag(FLAGS_max_compile_seconds)));
  server::SimulatorLimits limits;
  limits.max_expand_states = absl::GetFlag(FLAGS_max_expand_states);
  limits.max_expand_successors = absl::GetFlag(FLAGS_max_expand_successors);
  limits.max_expand_reply_bytes = absl::GetFlag(FLAGS_max_expand_reply_bytes);
  limits.max_spec_bytes = absl::GetFlag(FLAGS_max_spec_bytes);
  limits.max_queued_calls = absl::GetFlag(FLAGS_max_queued_calls);
  limits.workers = absl::GetFlag(FLAGS_workers);
  server::ServerRunner runner(server::ServerOptionsFromFlags("127.0.0.1:50052"));
  server::SimulatorServiceImpl service(simulator, runner.metrics(), cache, limits);
  runner.AddService(&service, server::kSimulatorServiceName);
  return server::ServeUntilSignal(runner, "symbolizer-sim");
}
