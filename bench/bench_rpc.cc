// bench_rpc: what the gRPC transport costs the planner.
// (1) Successors per second of Expand on the same batches of states, in-process (sim::Simulator's
// local generator) and over loopback gRPC to simulator services in this process, for three
// instances (PDDL blocks, sprite-blocks, bullet-blocks) and several batch sizes:
//   spec/call   SimulatorClient::Expand resending the TaskSpec on every call (the old wire use)
//   key 1x1     RemoteSimulator, task key, 1 replica, 1 RPC in flight (no sub-batches)
//   key 1x4     RemoteSimulator, 1 replica, batch split into up to 4 sub-batches in flight
//   key 2x4     RemoteSimulator, 2 replicas, up to 4 sub-batches in flight
//   key 2x8     RemoteSimulator, 2 replicas, up to 8 sub-batches in flight
// with each one's ratio to in-process. (2) Wall time of whole Plan calls through the three
// embedded services (planner -> grounder + simulator over loopback), median and p90.
//
//   bench_rpc [--min_time=0.5] [--plans=20] [--instances=pddl,sprite-blocks,bullet-blocks]
//             [--batches=1,16,64,256,1024]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "client/channel.h"
#include "client/planner_client.h"
#include "client/remote_simulator.h"
#include "client/simulator_client.h"
#include "server/common/server_runner.h"
#include "server/embedded/embedded_services.h"
#include "server/simulator/simulator_service.h"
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

using ExpandFn = std::function<absl::Status(absl::Span<const StateView>, ExpandResult&)>;

// Successors/s of `expand` over `states` in batches of `batch`, for at least `min_time` seconds.
double Rate(const ExpandFn& expand, const std::vector<StateView>& views, size_t batch,
            double min_time) {
  ExpandResult out;
  size_t successors = 0;
  const auto start = Clock::now();
  size_t next = 0;
  while (Seconds(Clock::now() - start) < min_time) {
    const size_t n = std::min(batch, views.size() - next);
    absl::Status status = expand(absl::Span<const StateView>(views.data() + next, n), out);
    if (!status.ok()) {
      std::fprintf(stderr, "expand failed: %s\n", status.ToString().c_str());
      return -1;
    }
    successors += out.num_successors();
    next = (next + n) % views.size();
  }
  return successors / Seconds(Clock::now() - start);
}

struct Instance {
  std::string label;
  TaskSpec spec;
  size_t max_states;  // breadth-first states in the benchmark set
  std::vector<size_t> batches;
};

// A simulator service on a loopback port, as a replica.
struct Replica {
  explicit Replica(const sim::WorldRegistry& registry)
      : simulator(registry), service(simulator, metrics) {
    server::ServerOptions options;
    options.listen = "127.0.0.1:0";
    runner = std::make_unique<server::ServerRunner>(options);
    runner->AddService(&service, server::kSimulatorServiceName);
  }
  sim::Simulator simulator;
  server::Metrics metrics;
  server::SimulatorServiceImpl service;
  std::unique_ptr<server::ServerRunner> runner;
};

int Main(int argc, char** argv) {
  double min_time = 0.5;
  int plans = 20;
  std::vector<std::string> wanted = {"pddl", "sprite-blocks", "bullet-blocks"};
  std::vector<size_t> only_batches;
  for (int i = 1; i < argc; ++i) {
    absl::string_view a = argv[i];
    if (absl::ConsumePrefix(&a, "--min_time=")) {
      if (!absl::SimpleAtod(a, &min_time)) return 2;
    } else if (absl::ConsumePrefix(&a, "--plans=")) {
      if (!absl::SimpleAtoi(a, &plans) || plans < 1) return 2;
    } else if (absl::ConsumePrefix(&a, "--instances=")) {
      wanted = absl::StrSplit(a, ',', absl::SkipEmpty());
    } else if (absl::ConsumePrefix(&a, "--batches=")) {
      for (absl::string_view b : absl::StrSplit(a, ',', absl::SkipEmpty())) {
        size_t v = 0;
        if (!absl::SimpleAtoi(b, &v) || v == 0) return 2;
        only_batches.push_back(v);
      }
    } else {
      std::fprintf(stderr,
                   "usage: bench_rpc [--min_time=S] [--plans=N] [--instances=W1,W2,...] "
                   "[--batches=B1,B2,...]\n");
      return 2;
    }
  }
  const std::string data = std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/";
  const std::string blocks = Slurp(data + "blocks.pddl");
  const std::string medium_domain = Slurp(data + "blocks_medium.pddl");
  const std::string medium = Slurp(data + "blocks_medium/problem10.pddl");
  std::vector<Instance> instances;
  for (const std::string& w : wanted) {
    if (w == "pddl" || w == "sprite-blocks") {
      instances.push_back({w + " blocks_medium/problem10",
                           TaskSpec{w, medium_domain, medium, ""},
                           4096,
                           {1, 16, 64, 256, 1024}});
    } else if (w == "bullet-blocks") {
      // Physics steps are slow: fewer states and smaller batches.
      instances.push_back({w + " blocks/problem1",
                           TaskSpec{w, blocks, Slurp(data + "blocks/problem1.pddl"), ""},
                           256,
                           {1, 16, 64}});
    } else {
      std::fprintf(stderr, "unknown instance %s\n", w.c_str());
      return 2;
    }
  }

  sim::WorldRegistry registry;
  sim::RegisterBuiltinWorlds(registry);
  sim::Simulator local(registry);
  Replica first(registry), second(registry);
  for (Replica* r : {&first, &second}) {
    if (absl::Status s = r->runner->Start(); !s.ok()) {
      std::fprintf(stderr, "%s\n", s.ToString().c_str());
      return 1;
    }
  }
  auto remote_with = [&](size_t replicas, size_t in_flight) {
    client::RemoteSimulatorOptions options;
    options.max_in_flight = in_flight;
    std::vector<std::string> addresses{first.runner->address()};
    if (replicas > 1) addresses.push_back(second.runner->address());
    return std::move(*client::RemoteSimulator::Connect(addresses, options));
  };
  std::unique_ptr<client::RemoteSimulator> remote11 = remote_with(1, 1);
  std::unique_ptr<client::RemoteSimulator> remote14 = remote_with(1, 4);
  std::unique_ptr<client::RemoteSimulator> remote24 = remote_with(2, 4);
  std::unique_ptr<client::RemoteSimulator> remote28 = remote_with(2, 8);
  client::SimulatorClient plain(client::MakeChannel(first.runner->address()));
  {
    // The fixed cost every Expand pays on this machine: an RPC that does no work.
    std::vector<double> rtt;
    for (int i = 0; i < 200; ++i) {
      const auto start = Clock::now();
      if (!plain.ListWorlds(Deadline::Infinite()).ok()) return 1;
      rtt.push_back(Seconds(Clock::now() - start));
    }
    std::sort(rtt.begin(), rtt.end());
    std::printf("loopback RPC round trip (ListWorlds): median %.0f us, p90 %.0f us\n",
                1e6 * rtt[rtt.size() / 2], 1e6 * rtt[rtt.size() * 9 / 10]);
  }

  for (const Instance& instance : instances) {
    absl::StatusOr<ResetResult> reset = local.Reset(instance.spec, false, Deadline::Infinite());
    if (!reset.ok()) {
      std::fprintf(stderr, "%s: %s\n", instance.label.c_str(), reset.status().ToString().c_str());
      return 1;
    }
    const TaskInfo& info = reset->info;
    auto in_process = local.Successors(instance.spec, Deadline::Infinite(), nullptr);
    if (!in_process.ok()) return 1;
    // Breadth-first layers from the initial state.
    std::vector<State> states{info.initial};
    for (size_t i = 0; i < states.size() && states.size() < instance.max_states; ++i) {
      std::vector<StateView> one{states[i].view()};
      ExpandResult out;
      if (!(*in_process)->Expand(one, out).ok()) return 1;
      for (size_t j = 0; j < out.num_successors() && states.size() < instance.max_states; ++j) {
        states.emplace_back(out.successor(j));
      }
    }
    std::vector<StateView> views;
    for (const State& s : states) views.push_back(s.view());
    ExpandResult all;
    if (!(*in_process)->Expand(views, all).ok()) return 1;
    const double per_state = static_cast<double>(all.num_successors()) / views.size();

    std::vector<std::pair<const char*, ExpandFn>> ways;
    ways.emplace_back("in-process", [&](absl::Span<const StateView> s, ExpandResult& out) {
      return (*in_process)->Expand(s, out);
    });
    ways.emplace_back("spec/call", [&](absl::Span<const StateView> s, ExpandResult& out) {
      return plain.Expand(instance.spec, s, convert::BoundsOf(info), Deadline::Infinite(), out);
    });
    std::vector<std::unique_ptr<SuccessorGenerator>> generators;
    for (auto& [name, remote] :
         {std::pair<const char*, client::RemoteSimulator*>{"key 1x1", remote11.get()},
          {"key 1x4", remote14.get()},
          {"key 2x4", remote24.get()},
          {"key 2x8", remote28.get()}}) {
      auto gen = remote->Successors(instance.spec, Deadline::Infinite(), nullptr);
      if (!gen.ok()) {
        std::fprintf(stderr, "%s\n", gen.status().ToString().c_str());
        return 1;
      }
      SuccessorGenerator* g = gen->get();
      generators.push_back(std::move(*gen));
      ways.emplace_back(name, [g](absl::Span<const StateView> s, ExpandResult& out) {
        return g->Expand(s, out);
      });
    }

    std::printf(
        "\n%s: %zu atoms, %zu actions, %zu states in the benchmark set, %.1f successors "
        "each\n",
        instance.label.c_str(), info.atoms.size(), info.actions.size(), states.size(), per_state);
    std::printf("%-6s", "batch");
    for (const auto& way : ways) std::printf(" %13s", way.first);
    std::printf("   ratio to in-process (spec/call, 1x1, 1x4, 2x4, 2x8)\n");
    for (size_t batch : only_batches.empty() ? instance.batches : only_batches) {
      std::vector<double> rates;
      for (const auto& way : ways) rates.push_back(Rate(way.second, views, batch, min_time));
      std::printf("%-6zu", batch);
      for (double r : rates) std::printf(" %13.0f", r);
      std::printf("  ");
      for (size_t i = 1; i < rates.size(); ++i)
        std::printf(" %6.1f%%", 100.0 * rates[i] / rates[0]);
      std::printf("\n");
    }
  }

  absl::StatusOr<std::unique_ptr<server::EmbeddedServices>> services =
      server::EmbeddedServices::Start(server::EmbeddedOptions());
  if (!services.ok()) {
    std::fprintf(stderr, "%s\n", std::string(services.status().message()).c_str());
    return 1;
  }
  client::PlannerClient planner(client::MakeChannel((*services)->planner_address()));
  PlanRequest request;
  request.domain_pddl = blocks;
  request.problem_pddl = Slurp(data + "blocks/problem1.pddl");
  std::vector<double> wall;
  for (int i = 0; i < plans; ++i) {
    const auto start = Clock::now();
    absl::StatusOr<PlanResult> r = planner.Plan(request, Budget(), Deadline::Infinite());
    if (!r.ok() || r->outcome != SearchOutcome::kSolved) return 1;
    wall.push_back(Seconds(Clock::now() - start));
  }
  std::sort(wall.begin(), wall.end());
  std::printf(
      "\nPlan blocks/problem1 through planner->grounder+sim (loopback): median %.1f ms, "
      "p90 %.1f ms over %d calls\n",
      1000 * wall[wall.size() / 2], 1000 * wall[wall.size() * 9 / 10], plans);
  return 0;
}

}  // namespace
}  // namespace symbolizer

int main(int argc, char** argv) { return symbolizer::Main(argc, argv); }
