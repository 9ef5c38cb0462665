// The planner binary's health follows its upstreams: NOT_SERVING while the grounder and the
// simulator are down, a plan sent then waits for them and succeeds once they come up, SERVING
// when both are, NOT_SERVING again when the only simulator dies, and a plan then fails at once
// UNAVAILABLE naming the simulator and why.
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <future>
#include <string>
#include <thread>

#include "absl/strings/str_cat.h"
#include "client/channel.h"
#include "client/planner_client.h"
#include "gmock/gmock.h"
#include "grpc_health/v1/health.grpc.pb.h"
#include "gtest/gtest.h"
#include "tests/integration/server_process.h"
#include "tests/testing/test_files.h"

namespace symbolizer {
namespace {

using ::testing::HasSubstr;
using HealthStatus = grpc::health::v1::HealthCheckResponse::ServingStatus;

const std::string kData = std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/";
const std::string kBin = std::string(SYMBOLIZER_BINARY_DIR) + "/server/";

// A port nobody listens on right now (the system's next ephemeral one).
int FreePort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof(addr);
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    close(fd);
    return 0;
  }
  close(fd);
  return ntohs(addr.sin_port);
}

HealthStatus Health(const std::string& address) {
  auto stub = grpc::health::v1::Health::NewStub(client::MakeChannel(address));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(2));
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse response;
  if (!stub->Check(&context, request, &response).ok()) {
    return grpc::health::v1::HealthCheckResponse::UNKNOWN;
  }
  return response.status();
}

// Polls until `address` reports `want`, for up to `seconds`.
bool BecomesHealth(const std::string& address, HealthStatus want, int seconds) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  while (std::chrono::steady_clock::now() < give_up) {
    if (Health(address) == want) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

TEST(ReadinessTest, PlannerHealthFollowsItsUpstreamsAndPlansWaitForThem) {
  const std::string sim_address = absl::StrCat("127.0.0.1:", FreePort());
  const std::string grounder_address = absl::StrCat("127.0.0.1:", FreePort());
  testing::ServerProcess planner;
  ASSERT_TRUE(planner.Start(
      kBin + "symbolizer-planner",
      {"--sim", sim_address, "--grounder", grounder_address, "--upstream_wait_seconds", "20"}))
      << planner.log();
  const grpc::health::v1::HealthCheckResponse::ServingStatus kServing =
      grpc::health::v1::HealthCheckResponse::SERVING;
  const grpc::health::v1::HealthCheckResponse::ServingStatus kNotServing =
      grpc::health::v1::HealthCheckResponse::NOT_SERVING;
  EXPECT_EQ(Health(planner.address()), kNotServing);

  PlanRequest request;
  request.domain_pddl = ReadTestFile(kData + "blocks.pddl");
  request.problem_pddl = ReadTestFile(kData + "blocks/problem1.pddl");
  client::PlannerClient client(client::MakeChannel(planner.address()));
  // Sent before the upstreams exist: it waits for them.
  std::future<absl::StatusOr<PlanResult>> early = std::async(std::launch::async, [&] {
    return client.Plan(request, Budget(), Deadline::In(absl::Seconds(60)));
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  EXPECT_EQ(Health(planner.address()), kNotServing);

  testing::ServerProcess sim, grounder;
  ASSERT_TRUE(sim.Start(kBin + "symbolizer-sim", {"--listen", sim_address})) << sim.log();
  ASSERT_TRUE(grounder.Start(kBin + "symbolizer-grounder",
                             {"--listen", grounder_address, "--backend", "oracle"}))
      << grounder.log();
  absl::StatusOr<PlanResult> result = early.get();
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->outcome, SearchOutcome::kSolved);
  EXPECT_TRUE(BecomesHealth(planner.address(), kServing, 10));

  // The only simulator dies: not ready again, and a plan fails at once, saying which upstream
  // is down and why. Before, it waited --upstream_wait_seconds and then said "health check
  // failed (4): Deadline Exceeded" of a port that refused connections.
  sim.Kill();
  EXPECT_TRUE(BecomesHealth(planner.address(), kNotServing, 10));
  const auto start = std::chrono::steady_clock::now();
  absl::StatusOr<PlanResult> late = client.Plan(request, Budget(), Deadline::In(absl::Seconds(60)));
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_FALSE(late.ok());
  EXPECT_EQ(late.status().code(), absl::StatusCode::kUnavailable) << late.status();
  EXPECT_THAT(std::string(late.status().message()),
              HasSubstr("simulator " + sim_address + ": connection refused"));
  EXPECT_LT(waited, 1.0);
}

}  // namespace
}  // namespace symbolizer
