// symbolizer-sim: the SimulatorService over every world this build has.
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

int main(int argc, char** argv) {
  using namespace symbolizer;
  server::ServerRunner::BlockShutdownSignals();
  SetVersionFlagText("symbolizer-sim");
  absl::SetProgramUsageMessage("symbolizer-sim --listen HOST:PORT: the simulator service");
  absl::ParseCommandLine(argc, argv);
  sim::WorldRegistry registry;
  sim::RegisterBuiltinWorlds(registry);
  const int capacity = absl::GetFlag(FLAGS_cache_capacity);
  sim::Simulator simulator(registry, static_cast<size_t>(capacity < 1 ? 1 : capacity));
  server::SimulatorServiceImpl service(simulator, static_cast<size_t>(capacity < 1 ? 1 : capacity));
  server::ServerRunner runner(server::ServerOptionsFromFlags("0.0.0.0:50052"));
  runner.AddService(&service, server::kSimulatorServiceName);
  return server::ServeUntilSignal(runner, "symbolizer-sim");
}
