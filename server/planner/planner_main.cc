// symbolizer-planner: the PlannerService, talking to a grounding service (--grounder ADDR) and
// one or more simulator replicas (--sim ADDR, repeatable): Expand batches are split into
// sub-batches sent to the replicas concurrently, and failed calls are retried on the others.
// With --sim_in_process it simulates itself with the built-in worlds instead.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "client/channel.h"
#include "client/remote_grounder.h"
#include "client/remote_simulator.h"
#include "core/util/build_info.h"
#include "core/util/command_line.h"
#include "server/common/main_util.h"
#include "server/execution/execution_service.h"
#include "server/grounding/grounding_service.h"
#include "server/planner/planner_service.h"
#include "server/planner/replica_metrics.h"
#include "server/planner/upstream_health.h"
#include "sim/simulator.h"
#include "sim/world/world.h"

ABSL_FLAG(std::string, grounder, "127.0.0.1:50053", "grounding service address");
ABSL_FLAG(std::vector<std::string>, sim, {"127.0.0.1:50052"},
          "simulator service address; repeat the flag (or give a comma list) for replicas");
ABSL_FLAG(bool, sim_in_process, false,
          "simulate in this process with the built-in worlds instead of calling --sim replicas "
          "(no RPC per Expand batch; for a planner deployed without simulator replicas)");
ABSL_FLAG(double, upstream_wait_seconds, 30,
          "a plan that arrives while the grounder or every simulator is not serving waits this "
          "long (within its deadline) for them before it fails UNAVAILABLE");
ABSL_FLAG(int, max_concurrent_plans, 4, "plans that run at once");
ABSL_FLAG(int, max_queued_plans, 16, "plans that may wait; more get RESOURCE_EXHAUSTED");
ABSL_FLAG(int64_t, max_plan_memory_mb, -1,
          "bound on each plan's search memory (a request's own bound applies when lower): -1, "
          "half of the memory this process may use (its cgroup's limit in a container) over "
          "--max_concurrent_plans; 0, none");
ABSL_FLAG(int64_t, max_memory_mb, -1,
          "refuse new plans and session messages (RESOURCE_EXHAUSTED) while this process holds "
          "over 90% of this many MB; -1: the machine's memory or the container's limit; 0: never");
ABSL_FLAG(int, max_sessions, 64, "execution sessions open at once; more get RESOURCE_EXHAUSTED");
ABSL_FLAG(double, session_idle_timeout, 300,
          "seconds an execution session may wait for the controller before it is reaped");
ABSL_FLAG(int, expand_batch, 64, "states a search expands per step (split over the replicas)");
ABSL_FLAG(int, expand_in_flight, 4, "sub-batches of one Expand step in flight at once");
ABSL_FLAG(double, sim_attempt_timeout, 5,
          "seconds one simulator call (Expand, Step, Render) may take before it is retried on "
          "another replica; 0: only the plan's deadline");
// How the planner connects to the grounder and the simulators (its own --tls_* flags are about
// the port it serves).
ABSL_FLAG(std::string, upstream_tls_ca, "",
          "PEM CA bundle for the grounder's and simulators' certificates: connect with TLS");
ABSL_FLAG(std::string, upstream_tls_cert, "",
          "PEM client certificate presented to the grounder and simulators (mutual TLS)");
ABSL_FLAG(std::string, upstream_tls_key, "", "PEM private key of --upstream_tls_cert");
ABSL_FLAG(std::string, upstream_tls_server_name, "",
          "name expected in the upstream certificates instead of the address's host");
ABSL_FLAG(std::string, upstream_auth_token_file, "",
          "file with the bearer token sent to the grounder and simulators (needs upstream TLS)");

int main(int argc, char** argv) {
  using namespace symbolizer;
  server::ServerRunner::BlockShutdownSignals();
  SetVersionFlagText("symbolizer-planner");
  absl::SetProgramUsageMessage(
      "symbolizer-planner --listen HOST:PORT --grounder ADDR (--sim ADDR [--sim ADDR ...] | "
      "--sim_in_process)");
  std::vector<std::string> args(argv, argv + argc);
  args = MergeRepeatedFlag(std::move(args), "sim");
  std::vector<char*> merged = ArgvOf(args);
  absl::ParseCommandLine(static_cast<int>(args.size()), merged.data());

  client::ChannelSecurityFiles upstream;
  upstream.ca_file = absl::GetFlag(FLAGS_upstream_tls_ca);
  upstream.cert_file = absl::GetFlag(FLAGS_upstream_tls_cert);
  upstream.key_file = absl::GetFlag(FLAGS_upstream_tls_key);
  upstream.server_name = absl::GetFlag(FLAGS_upstream_tls_server_name);
  upstream.token_file = absl::GetFlag(FLAGS_upstream_auth_token_file);
  absl::StatusOr<client::ChannelSecurity> security = client::LoadChannelSecurity(upstream);
  if (!security.ok()) {
    std::fprintf(stderr, "symbolizer-planner: %s\n",
                 std::string(security.status().message()).c_str());
    return 2;
  }

  client::RemoteSimulatorOptions remote;
  remote.batch_size = static_cast<size_t>(std::max(1, absl::GetFlag(FLAGS_expand_batch)));
  remote.max_in_flight = static_cast<size_t>(std::max(1, absl::GetFlag(FLAGS_expand_in_flight)));
  const double attempt_seconds = absl::GetFlag(FLAGS_sim_attempt_timeout);
  remote.attempt_timeout =
      attempt_seconds > 0 ? absl::Seconds(attempt_seconds) : absl::InfiniteDuration();
  remote.security = *security;  // every channel this process opens (simulators, grounder)

  // Health tells the truth: NOT_SERVING until the grounder and a simulator are.
  server::ServerOptions server_options =
      server::ServerOptionsFromFlags("127.0.0.1:50051", server::kRequestMessageBytes);
  server_options.serving_at_start = false;
  server::ServerRunner runner(server_options);
  // Attempts and fail-overs per --sim replica, on this planner's /metrics.
  std::optional<server::ReplicaMetrics> replica_metrics;
  sim::WorldRegistry registry;
  std::unique_ptr<SimulatorPort> simulator;
  if (absl::GetFlag(FLAGS_sim_in_process)) {
    sim::RegisterBuiltinWorlds(registry);
    simulator = std::make_unique<sim::Simulator>(registry, /*cache_capacity=*/64, TaskLimits{},
                                                 absl::Seconds(60), remote.batch_size);
  } else {
    remote.observer = &replica_metrics.emplace(runner.metrics());
    absl::StatusOr<std::unique_ptr<client::RemoteSimulator>> remote_simulator =
        client::RemoteSimulator::Connect(absl::GetFlag(FLAGS_sim), remote);
    if (!remote_simulator.ok()) {
      std::fprintf(stderr, "symbolizer-planner: %s\n",
                   std::string(remote_simulator.status().message()).c_str());
      return 2;
    }
    simulator = *std::move(remote_simulator);
  }
  client::RemoteGrounder grounder(client::MakeChannel(absl::GetFlag(FLAGS_grounder), *security));

  server::UpstreamHealthOptions watch;
  watch.grounder = absl::GetFlag(FLAGS_grounder);
  if (!absl::GetFlag(FLAGS_sim_in_process)) watch.simulators = absl::GetFlag(FLAGS_sim);
  watch.max_wait = absl::Seconds(std::max(0.0, absl::GetFlag(FLAGS_upstream_wait_seconds)));
  std::string last_problems = "?";  // only the watcher thread touches it
  server::UpstreamHealth upstreams(
      watch,
      [&security](const std::string& address) { return client::MakeChannel(address, *security); },
      [&runner, &last_problems](bool ready, const std::string& problems) {
        runner.SetServing(ready);
        if (problems == last_problems) return;
        last_problems = problems;
        std::fprintf(stderr, "symbolizer-planner: %s\n",
                     problems.empty() ? "upstreams serving"
                                      : ("upstreams not serving: " + problems).c_str());
      });

  server::PlannerServiceOptions options;
  options.max_concurrent_plans = absl::GetFlag(FLAGS_max_concurrent_plans);
  options.max_queued_plans = absl::GetFlag(FLAGS_max_queued_plans);
  const int64_t memory_mb = absl::GetFlag(FLAGS_max_plan_memory_mb);
  options.max_plan_memory_bytes = memory_mb > 0 ? memory_mb << 20 : memory_mb;
  const int64_t process_mb = absl::GetFlag(FLAGS_max_memory_mb);
  options.max_memory_bytes = process_mb > 0 ? process_mb << 20 : process_mb;
  options.await_upstreams = [&upstreams](const Deadline& deadline, const CancellationFlag* cancel) {
    return upstreams.AwaitReady(deadline, cancel);
  };
  server::PlannerServiceImpl service(*simulator, grounder, runner.metrics(), options);
  server::ExecutionServiceOptions execution;
  execution.max_sessions = absl::GetFlag(FLAGS_max_sessions);
  execution.idle_timeout = absl::Seconds(absl::GetFlag(FLAGS_session_idle_timeout));
  execution.max_concurrent_steps = options.max_concurrent_plans;
  execution.max_plan_memory_bytes = options.max_plan_memory_bytes;
  execution.max_memory_bytes = options.max_memory_bytes;
  server::ExecutionServiceImpl execution_service(*simulator, grounder, runner.metrics(), execution);
  // The grounding service proxied, so a controller needs only this address.
  server::GroundingServiceImpl grounding_proxy(
      grounder, runner.metrics(), [&grounder](const Deadline& d) { return grounder.Describe(d); });
  runner.AddService(&service, server::kPlannerServiceName);
  runner.AddService(&execution_service, server::kExecutionServiceName);
  runner.AddService(&grounding_proxy, server::kGroundingServiceName);
  return server::ServeUntilSignal(runner, "symbolizer-planner",
                                  [&] { runner.SetServing(upstreams.ready()); });
}
