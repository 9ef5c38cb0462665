// bench_rpc: what the gRPC transport costs the planner. (1) Successors per second of Expand on
// the same batch of states, in-process (sim::Simulator's local generator) and over loopback
// gRPC (RemoteSimulator -> symbolizer-sim service), for several batch sizes, with the ratio.
// (2) Wall time of whole Plan calls through the three embedded services (planner -> grounder +
// simulator over loopback), median and p90.
//
//   bench_rpc [--min_time=1.0] [--problem=blocks_medium/problem10.pddl] [--plans=20]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "client/channel.h"
#include "client/planner_client.h"
#include "client/remote_simulator.h"
#include "server/embedded/embedded_services.h"
#include "sim/simulator.h"

namespace symbolizer {
namespace {

using Clock = std::chrono::steady_clock;

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// Successors/s of `gen` over `states` in batches of `batch`, for at least `min_time` seconds.
double Rate(SuccessorGenerator& gen, const std::vector<State>& states, size_t batch,
            double min_time) {
  std::vector<StateView> views;
  for (const State& s : states) views.push_back(s.view());
  ExpandResult out;
  size_t successors = 0;
  const auto start = Clock::now();
  size_t next = 0;
  while (Seconds(Clock::now() - start) < min_time) {
    const size_t n = std::min(batch, views.size() - next);
    if (!gen.Expand(absl::Span<const StateView>(views.data() + next, n), out).ok()) return -1;
    successors += out.num_successors();
    next = (next + n) % views.size();
  }
  return successors / Seconds(Clock::now() - start);
}

int Main(int argc, char** argv) {
  double min_time = 1.0;
  int plans = 20;
  std::string problem = "blocks_medium/problem10.pddl";
  for (int i = 1; i < argc; ++i) {
    absl::string_view a = argv[i];
    if (absl::ConsumePrefix(&a, "--min_time=")) {
      if (!absl::SimpleAtod(a, &min_time)) return 2;
    } else if (absl::ConsumePrefix(&a, "--plans=")) {
      if (!absl::SimpleAtoi(a, &plans) || plans < 1) return 2;
    } else if (absl::ConsumePrefix(&a, "--problem=")) {
      problem = std::string(a);
    } else {
      std::fprintf(stderr, "usage: bench_rpc [--min_time=S] [--problem=REL] [--plans=N]\n");
      return 2;
    }
  }
  const std::string data = std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/";
  const std::string domain_file =
      data + problem.substr(0, problem.find('/')) + ".pddl";
  TaskSpec spec{"pddl", Slurp(domain_file), Slurp(data + problem), ""};

  absl::StatusOr<std::unique_ptr<server::EmbeddedServices>> services =
      server::EmbeddedServices::Start(server::EmbeddedOptions());
  if (!services.ok()) {
    std::fprintf(stderr, "%s\n", std::string(services.status().message()).c_str());
    return 1;
  }
  sim::WorldRegistry registry;
  sim::RegisterBuiltinWorlds(registry);
  sim::Simulator local(registry);
  absl::StatusOr<ResetResult> reset = local.Reset(spec, false, Deadline::Infinite());
  if (!reset.ok()) {
    std::fprintf(stderr, "%s\n", std::string(reset.status().message()).c_str());
    return 1;
  }
  auto in_process = local.Successors(spec, Deadline::Infinite(), nullptr);
  // Breadth-first layers from the initial state: up to 4096 distinct-enough states.
  std::vector<State> states{reset->info.initial};
  for (size_t i = 0; i < states.size() && states.size() < 4096; ++i) {
    std::vector<StateView> one{states[i].view()};
    ExpandResult out;
    if (!(*in_process)->Expand(one, out).ok()) return 1;
    for (size_t j = 0; j < out.num_successors() && states.size() < 4096; ++j) {
      states.emplace_back(out.successor(j));
    }
  }
  auto remote = client::RemoteSimulator::Connect({(*services)->simulator_address()});
  auto over_rpc = (*remote)->Successors(spec, Deadline::Infinite(), nullptr);
  if (!over_rpc.ok()) return 1;

  std::printf("task %s: %zu atoms, %zu actions, %zu states in the benchmark batch\n",
              problem.c_str(), reset->info.atoms.size(), reset->info.actions.size(),
              states.size());
  std::printf("%-8s %16s %16s %8s\n", "batch", "in-process/s", "loopback-gRPC/s", "ratio");
  for (size_t batch : {1, 16, 64, 256}) {
    const double a = Rate(**in_process, states, batch, min_time);
    const double b = Rate(**over_rpc, states, batch, min_time);
    std::printf("%-8zu %16.0f %16.0f %7.1f%%\n", batch, a, b, 100.0 * b / a);
  }

  client::PlannerClient planner(client::MakeChannel((*services)->planner_address()));
  PlanRequest request;
  request.domain_pddl = Slurp(data + "blocks.pddl");
  request.problem_pddl = Slurp(data + "blocks/problem1.pddl");
  std::vector<double> wall;
  for (int i = 0; i < plans; ++i) {
    const auto start = Clock::now();
    absl::StatusOr<PlanResult> r = planner.Plan(request, Budget(), Deadline::Infinite());
    if (!r.ok() || r->outcome != SearchOutcome::kSolved) return 1;
    wall.push_back(Seconds(Clock::now() - start));
  }
  std::sort(wall.begin(), wall.end());
  std::printf("Plan blocks/problem1 through planner->grounder+sim (loopback): median %.1f ms, "
              "p90 %.1f ms over %d calls\n",
              1000 * wall[wall.size() / 2], 1000 * wall[wall.size() * 9 / 10], plans);
  return 0;
}

}  // namespace
}  // namespace symbolizer

int main(int argc, char** argv) { return symbolizer::Main(argc, argv); }
