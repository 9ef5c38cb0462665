// Fan-out and fail-over over real processes on loopback: two symbolizer-sim replicas, a
// grounder and planners (--sim one replica, or both). A plan gives the same result on one
// replica as on two (sub-batches are merged in order); SIGKILL of one replica in the middle of
// a search is survived (the plan completes, validates, and is still the same plan), and so is
// one that hangs (SIGSTOP) once its attempts time out; killing every replica fails the plan with
// UNAVAILABLE. The planner's /metrics counts the attempts and fail-overs per replica. Also the
// task-key contract of Expand.
#include <signal.h>

#include <memory>
#include <regex>
#include <string>

#include "client/channel.h"
#include "client/planner_client.h"
#include "gtest/gtest.h"
#include "proto/convert/convert.h"
#include "symbolizer/v1/simulator.grpc.pb.h"
#include "tests/integration/server_process.h"
#include "tests/testing/scrape.h"
#include "tests/testing/test_files.h"

namespace symbolizer {
namespace {

const std::string kData = std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/";
const std::string kBin = std::string(SYMBOLIZER_BINARY_DIR) + "/server/";

// A plan that takes a while (tens of thousands of expansions, several progress events) but
// always finishes: greedy best-first search on a PDDLGym blocks_medium problem, planned as given
// (no grounding), in small Expand steps.
v1::PlanRequest SlowRequest() {
  v1::PlanRequest request;
  request.set_world("pddl");
  request.set_domain_pddl(ReadTestFile(kData + "blocks_medium.pddl"));
  request.set_problem_pddl(ReadTestFile(kData + "blocks_medium/problem1.pddl"));
  request.mutable_ground_observation()->set_value(false);
  request.set_engine("gbfs");
  return request;
}

std::vector<std::string> PlanNames(const v1::PlanResponse& response) {
  std::vector<std::string> names;
  for (const v1::Action& a : response.plan().actions()) {
    names.push_back(convert::FromProto(a).ToString());
  }
  return names;
}

class FailoverTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(sim_a_.Start(kBin + "symbolizer-sim", {})) << sim_a_.log();
    ASSERT_TRUE(sim_b_.Start(kBin + "symbolizer-sim", {})) << sim_b_.log();
    ASSERT_TRUE(grounder_.Start(kBin + "symbolizer-grounder", {"--backend", "oracle"}))
        << grounder_.log();
  }
  // A planner over `sims`, with small Expand steps so a search makes many calls.
  void StartPlanner(testing::ServerProcess& planner, const std::vector<std::string>& sims,
                    std::vector<std::string> args = {}) {
    args.insert(args.end(), {"--grounder", grounder_.address(), "--expand_batch", "32"});
    for (const std::string& s : sims) {
      args.push_back("--sim");
      args.push_back(s);
    }
    ASSERT_TRUE(planner.Start(kBin + "symbolizer-planner", args)) << planner.log();
  }

  testing::ServerProcess sim_a_, sim_b_, grounder_;
};

TEST_F(FailoverTest, OneReplicaAndTwoReplicasGiveTheSamePlan) {
  testing::ServerProcess one, two;
  StartPlanner(one, {sim_a_.address()});
  StartPlanner(two, {sim_a_.address(), sim_b_.address()});
  client::PlannerClient on_one(client::MakeChannel(one.address()));
  client::PlannerClient on_two(client::MakeChannel(two.address()));
  const v1::PlanRequest request = SlowRequest();
  absl::StatusOr<v1::PlanResponse> a = on_one.Plan(request, Deadline::In(absl::Seconds(120)));
  absl::StatusOr<v1::PlanResponse> b = on_two.Plan(request, Deadline::In(absl::Seconds(120)));
  ASSERT_TRUE(a.ok()) << a.status();
  ASSERT_TRUE(b.ok()) << b.status();
  ASSERT_EQ(a->outcome(), v1::OUTCOME_SOLVED);
  EXPECT_TRUE(a->validated());
  EXPECT_EQ(b->outcome(), a->outcome());
  EXPECT_EQ(b->validated(), a->validated());
  EXPECT_EQ(PlanNames(*b), PlanNames(*a));
  EXPECT_EQ(b->stats().expanded(), a->stats().expanded());
  EXPECT_EQ(b->stats().generated(), a->stats().generated());
  EXPECT_EQ(b->stats().successor_calls(), a->stats().successor_calls());
}

// The port a binary started with --metrics_listen serves /metrics on (0 when it said none).
int MetricsPort(const testing::ServerProcess& process) {
  std::smatch m;
  return std::regex_search(process.log(), m, std::regex("metrics on port (\\d+)")) ? std::stoi(m[1])
                                                                                   : 0;
}

TEST_F(FailoverTest, ReplicaKilledMidPlanThePlanStillCompletesAndValidates) {
  testing::ServerProcess reference, planner;
  StartPlanner(reference, {sim_a_.address()});
  StartPlanner(planner, {sim_a_.address(), sim_b_.address()}, {"--metrics_listen", "127.0.0.1:0"});
  const v1::PlanRequest request = SlowRequest();
  absl::StatusOr<v1::PlanResponse> expected =
      client::PlannerClient(client::MakeChannel(reference.address()))
          .Plan(request, Deadline::In(absl::Seconds(120)));
  ASSERT_TRUE(expected.ok()) << expected.status();
  ASSERT_EQ(expected->outcome(), v1::OUTCOME_SOLVED);

  // Kill replica B at the first progress event: the search is under way, with sub-batches
  // spread over both replicas.
  int64_t expanded_at_kill = -1;
  client::PlannerClient client(client::MakeChannel(planner.address()));
  absl::StatusOr<v1::PlanResponse> response = client.PlanStream(
      request, Deadline::In(absl::Seconds(120)), [&](const SearchProgress& progress) {
        if (expanded_at_kill < 0 && progress.expanded > 0) {
          expanded_at_kill = progress.expanded;
          sim_b_.Kill();
        }
      });
  ASSERT_GT(expanded_at_kill, 0) << "the plan ended before a progress event: too small a problem";
  ASSERT_TRUE(response.ok()) << response.status();
  EXPECT_LT(expanded_at_kill, response->stats().expanded()) << "killed after the search ended";
  EXPECT_EQ(response->outcome(), v1::OUTCOME_SOLVED);
  EXPECT_TRUE(response->validated());
  // Fail-over changes who computes, not what: the same plan and the same search.
  EXPECT_EQ(PlanNames(*response), PlanNames(*expected));
  EXPECT_EQ(response->stats().expanded(), expected->stats().expanded());

  // The planner's metrics say what happened, per replica as configured: both served calls, B's
  // calls failed UNAVAILABLE once it was gone and were failed over, A's never were.
  const int port = MetricsPort(planner);
  ASSERT_NE(port, 0) << planner.log();
  const std::string text = testing::HttpGet(port, "/metrics");
  const std::string a = "replica=\"" + sim_a_.address() + "\"";
  const std::string b = "replica=\"" + sim_b_.address() + "\"";
  const std::string attempts = "symbolizer_simulator_client_attempts_total";
  const std::string failovers = "symbolizer_simulator_client_failovers_total";
  EXPECT_GT(testing::SeriesValue(text, attempts, {a, "grpc_status=\"OK\""}), 0) << text;
  EXPECT_GT(testing::SeriesValue(text, attempts, {b, "grpc_status=\"OK\""}), 0) << text;
  EXPECT_GT(testing::SeriesValue(text, attempts, {b, "grpc_status=\"UNAVAILABLE\""}), 0) << text;
  EXPECT_EQ(testing::SeriesValue(text, attempts, {a, "grpc_status=\"UNAVAILABLE\""}), -1) << text;
  EXPECT_GT(testing::SeriesValue(text, failovers, {b}), 0) << text;
  EXPECT_EQ(testing::SeriesValue(text, failovers, {a}), -1) << text;
}

// A replica that hangs (SIGSTOP: the connection stays up, nothing answers) is left behind by
// the attempt timeout, and its calls are retried on the other replica.
TEST_F(FailoverTest, HungReplicaIsPassedOverAfterTheAttemptTimeout) {
  testing::ServerProcess reference, planner;
  StartPlanner(reference, {sim_a_.address()});
  StartPlanner(planner, {sim_a_.address(), sim_b_.address()}, {"--sim_attempt_timeout", "0.5"});
  const v1::PlanRequest request = SlowRequest();
  absl::StatusOr<v1::PlanResponse> expected =
      client::PlannerClient(client::MakeChannel(reference.address()))
          .Plan(request, Deadline::In(absl::Seconds(120)));
  ASSERT_TRUE(expected.ok()) << expected.status();

  int64_t expanded_at_stop = -1;
  client::PlannerClient client(client::MakeChannel(planner.address()));
  absl::StatusOr<v1::PlanResponse> response = client.PlanStream(
      request, Deadline::In(absl::Seconds(120)), [&](const SearchProgress& progress) {
        if (expanded_at_stop < 0 && progress.expanded > 0) {
          expanded_at_stop = progress.expanded;
          EXPECT_TRUE(sim_b_.Pause());
        }
      });
  sim_b_.Resume();
  ASSERT_GT(expanded_at_stop, 0);
  ASSERT_TRUE(response.ok()) << response.status();
  EXPECT_LT(expanded_at_stop, response->stats().expanded()) << "stopped after the search ended";
  EXPECT_EQ(response->outcome(), v1::OUTCOME_SOLVED);
  EXPECT_TRUE(response->validated());
  EXPECT_EQ(PlanNames(*response), PlanNames(*expected));
}

TEST_F(FailoverTest, EveryReplicaKilledFailsThePlanWithUnavailable) {
  testing::ServerProcess planner;
  StartPlanner(planner, {sim_a_.address(), sim_b_.address()});
  bool killed = false;
  client::PlannerClient client(client::MakeChannel(planner.address()));
  absl::StatusOr<v1::PlanResponse> response = client.PlanStream(
      SlowRequest(), Deadline::In(absl::Seconds(120)), [&](const SearchProgress& progress) {
        if (!killed && progress.expanded > 0) {
          killed = true;
          sim_a_.Kill();
          sim_b_.Kill();
        }
      });
  ASSERT_TRUE(killed);
  ASSERT_FALSE(response.ok());
  EXPECT_EQ(response.status().code(), absl::StatusCode::kUnavailable) << response.status();
}

// Expand by task key: unknown key without a spec is FAILED_PRECONDITION (the client then sends
// the spec); spec plus key teaches the replica the key; a key that does not match its spec is
// INVALID_ARGUMENT.
TEST_F(FailoverTest, ExpandByTaskKey) {
  auto stub = v1::SimulatorService::NewStub(client::MakeChannel(sim_a_.address()));
  const v1::PlanRequest plan = SlowRequest();
  TaskSpec spec{"pddl", plan.domain_pddl(), plan.problem_pddl(), ""};
  v1::ResetRequest reset_request;
  convert::ToProto(spec, reset_request.mutable_spec());
  v1::ResetResponse reset;
  {
    grpc::ClientContext context;
    ASSERT_TRUE(stub->Reset(&context, reset_request, &reset).ok());
  }
  v1::ExpandRequest request;
  request.set_num_states(1);
  request.set_bits(reset.info().initial().bits());
  request.set_task_key(convert::TaskKey(spec));
  auto expand = [&](const v1::ExpandRequest& r, v1::ExpandResponse* out) {
    grpc::ClientContext context;
    return stub->Expand(&context, r, out);
  };
  v1::ExpandResponse response;
  // Reset compiled the task but was not given a key: the replica does not know it yet.
  EXPECT_EQ(expand(request, &response).error_code(), grpc::StatusCode::FAILED_PRECONDITION);

  v1::ExpandRequest with_spec = request;
  convert::ToProto(spec, with_spec.mutable_spec());
  v1::ExpandResponse full;
  ASSERT_TRUE(expand(with_spec, &full).ok());
  EXPECT_GT(full.action_size(), 0);

  v1::ExpandResponse by_key;
  ASSERT_TRUE(expand(request, &by_key).ok());
  // The replica says how long each batch took; the successors are the same.
  EXPECT_GT(full.expand_seconds(), 0);
  EXPECT_GT(by_key.expand_seconds(), 0);
  full.clear_expand_seconds();
  by_key.clear_expand_seconds();
  EXPECT_EQ(by_key.SerializeAsString(), full.SerializeAsString());

  v1::ExpandRequest wrong = with_spec;
  wrong.set_task_key(std::string(32, 'x'));
  EXPECT_EQ(expand(wrong, &response).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

}  // namespace
}  // namespace symbolizer
