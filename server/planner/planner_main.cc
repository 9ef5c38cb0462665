// symbolizer-planner: the PlannerService, talking to a grounding service (--grounder ADDR) and
// one or more simulator replicas (--sim ADDR, repeatable): Expand batches are split into
// sub-batches sent to the replicas concurrently, and failed calls are retried on the others.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "client/channel.h"
#include "client/remote_grounder.h"
#include "client/remote_simulator.h"
#include "server/common/main_util.h"
#include "server/planner/planner_service.h"

ABSL_FLAG(std::string, grounder, "127.0.0.1:50053", "grounding service address");
ABSL_FLAG(std::vector<std::string>, sim, {"127.0.0.1:50052"},
          "simulator service address; repeat the flag (or give a comma list) for replicas");
ABSL_FLAG(int, max_concurrent_plans, 4, "plans that run at once");
ABSL_FLAG(int, max_queued_plans, 16, "plans that may wait; more get RESOURCE_EXHAUSTED");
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
  absl::SetProgramUsageMessage(
      "symbolizer-planner --listen HOST:PORT --grounder ADDR --sim ADDR [--sim ADDR ...]");
  std::vector<std::string> args(argv, argv + argc);
  args = server::MergeRepeatedFlag(std::move(args), "sim");
  std::vector<char*> merged = server::ArgvOf(args);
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
  // Every channel this process opens (simulators, grounder) uses it.
  client::SetDefaultChannelSecurity(*std::move(security));

  client::RemoteSimulatorOptions remote;
  remote.batch_size = static_cast<size_t>(std::max(1, absl::GetFlag(FLAGS_expand_batch)));
  remote.max_in_flight = static_cast<size_t>(std::max(1, absl::GetFlag(FLAGS_expand_in_flight)));
  const double attempt_seconds = absl::GetFlag(FLAGS_sim_attempt_timeout);
  remote.attempt_timeout =
      attempt_seconds > 0 ? absl::Seconds(attempt_seconds) : absl::InfiniteDuration();
  absl::StatusOr<std::unique_ptr<client::RemoteSimulator>> simulator =
      client::RemoteSimulator::Connect(absl::GetFlag(FLAGS_sim), remote);
  if (!simulator.ok()) {
    std::fprintf(stderr, "symbolizer-planner: %s\n",
                 std::string(simulator.status().message()).c_str());
    return 2;
  }
  client::RemoteGrounder grounder(client::MakeChannel(absl::GetFlag(FLAGS_grounder)));
  server::PlannerServiceOptions options;
  options.max_concurrent_plans = absl::GetFlag(FLAGS_max_concurrent_plans);
  options.max_queued_plans = absl::GetFlag(FLAGS_max_queued_plans);
  server::PlannerServiceImpl service(**simulator, grounder, options);
  server::ServerRunner runner(server::ServerOptionsFromFlags("0.0.0.0:50051"));
  runner.AddService(&service, server::kPlannerServiceName);
  return server::ServeUntilSignal(runner, "symbolizer-planner");
}
