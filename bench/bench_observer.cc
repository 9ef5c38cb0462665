// bench_observer: the cost of the RPC observer (server/common/rpc_observer.h) per call. One
// simulator service is started three times on loopback, the same calls are made to each, in
// interleaved rounds so machine noise hits all three alike:
//   off      no observer (ServerOptions::observe_rpcs = false)
//   metrics  observer with request ids and Prometheus series, no RPC log
//   log      observer and a JSON line per call written to /dev/null
// for ListWorlds (the smallest RPC: the observer's cost shows the most) and Expand of 64 states.
//
//   bench_observer [--calls N] [--rounds R] [--problem blocks/problem1.pddl]
#include <time.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/time/clock.h"
#include "client/channel.h"
#include "client/simulator_client.h"
#include "proto/convert/convert.h"
#include "server/common/metrics.h"
#include "server/common/server_runner.h"
#include "server/simulator/simulator_service.h"
#include "sim/simulator.h"

ABSL_FLAG(int, calls, 2000, "calls per configuration and round");
ABSL_FLAG(int, rounds, 5, "interleaved rounds");
ABSL_FLAG(std::string, problem, "blocks/problem1.pddl", "PDDLGym problem under the shared data");

namespace {

using namespace symbolizer;

// CPU seconds of the whole process (client, server and gRPC threads): less exposed to the
// other jobs on a shared machine than wall time.
double ProcessCpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Config {
  const char* name = "";
  bool observe = true;
  bool log = false;
  std::unique_ptr<server::ServerRunner> runner;
  std::unique_ptr<client::SimulatorClient> client;
  double list_seconds = 0;
  double expand_seconds = 0;
  double list_cpu = 0;
  double expand_cpu = 0;
};

}  // namespace

int main(int argc, char** argv) {
  absl::ParseCommandLine(argc, argv);
  const int calls = absl::GetFlag(FLAGS_calls);
  const int rounds = absl::GetFlag(FLAGS_rounds);
  const std::string data = std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/";
  const TaskSpec spec{"pddl", Slurp(data + "blocks.pddl"),
                      Slurp(data + absl::GetFlag(FLAGS_problem)), ""};

  sim::WorldRegistry registry;
  sim::RegisterBuiltinWorlds(registry);
  sim::Simulator simulator(registry);
  server::Metrics service_metrics;
  server::SimulatorServiceImpl service(simulator, service_metrics);
  std::FILE* devnull = std::fopen("/dev/null", "w");

  std::vector<Config> configs(3);
  configs[0].name = "off";
  configs[0].observe = false;
  configs[1].name = "metrics";
  configs[2].name = "log";
  configs[2].log = true;
  for (Config& c : configs) {
    server::ServerOptions options;
    options.observe_rpcs = c.observe;
    if (c.log) {
      options.rpc_log = [devnull](absl::string_view line) {
        std::string out(line);
        out += '\n';
        std::fwrite(out.data(), 1, out.size(), devnull);
      };
    }
    c.runner = std::make_unique<server::ServerRunner>(options);
    c.runner->AddService(&service, server::kSimulatorServiceName);
    if (absl::Status s = c.runner->Start(); !s.ok()) {
      std::fprintf(stderr, "bench_observer: %s\n", std::string(s.message()).c_str());
      return 1;
    }
    c.client = std::make_unique<client::SimulatorClient>(client::MakeChannel(c.runner->address()));
  }

  absl::StatusOr<ResetResult> reset =
      configs[0].client->Reset(spec, false, Deadline::In(absl::Seconds(60)));
  if (!reset.ok()) {
    std::fprintf(stderr, "bench_observer: %s\n", std::string(reset.status().message()).c_str());
    return 1;
  }
  const TaskInfo& info = reset->info;
  const std::string key = convert::TaskKey(spec);
  std::vector<StateView> states(64, info.initial.view());
  ExpandResult out;

  for (int r = 0; r < rounds + 1; ++r) {  // round 0 warms up every server and channel
    for (size_t k = 0; k < configs.size(); ++k) {
      Config& c = configs[(k + r) % configs.size()];  // rotated: no config always goes first
      absl::Time start = absl::Now();
      double cpu = ProcessCpuSeconds();
      for (int i = 0; i < calls; ++i) {
        if (!c.client->ListWorlds(Deadline::In(absl::Seconds(10))).ok()) return 1;
      }
      const double list = absl::ToDoubleSeconds(absl::Now() - start);
      const double list_cpu = ProcessCpuSeconds() - cpu;
      start = absl::Now();
      cpu = ProcessCpuSeconds();
      for (int i = 0; i < calls; ++i) {
        absl::Status s = c.client->Expand(spec, states, convert::BoundsOf(info),
                                          Deadline::In(absl::Seconds(10)), out, key);
        if (!s.ok()) {
          std::fprintf(stderr, "bench_observer: %s\n", std::string(s.message()).c_str());
          return 1;
        }
      }
      const double expand = absl::ToDoubleSeconds(absl::Now() - start);
      const double expand_cpu = ProcessCpuSeconds() - cpu;
      if (r > 0) {
        c.list_seconds += list;
        c.expand_seconds += expand;
        c.list_cpu += list_cpu;
        c.expand_cpu += expand_cpu;
      }
    }
  }
  const double n = static_cast<double>(calls) * rounds;
  std::printf("%-8s %13s %9s %13s %13s %9s %13s\n", "config", "ListWorlds/s", "vs off",
              "CPU us/call", "Expand64/s", "vs off", "CPU us/call");
  for (const Config& c : configs) {
    std::printf("%-8s %13.0f %8.1f%% %13.1f %13.0f %8.1f%% %13.1f\n", c.name, n / c.list_seconds,
                100.0 * configs[0].list_seconds / c.list_seconds, 1e6 * c.list_cpu / n,
                n / c.expand_seconds, 100.0 * configs[0].expand_seconds / c.expand_seconds,
                1e6 * c.expand_cpu / n);
  }
  // The metrics part alone: what one call's metrics (three labelled series looked up; a counter,
  // a gauge twice and a histogram updated) cost, without gRPC.
  const int records = 200000;
  server::Metrics metrics;
  const absl::Time start = absl::Now();
  for (int i = 0; i < records; ++i) {
    metrics.RpcStarted("symbolizer.v1.SimulatorService/Expand");
    metrics.RpcFinished("symbolizer.v1.SimulatorService/Expand", "OK", 1e-3);
  }
  std::printf("Metrics of one call alone: %.2f us/call\n",
              1e6 * absl::ToDoubleSeconds(absl::Now() - start) / records);
  std::fclose(devnull);
  return 0;
}
