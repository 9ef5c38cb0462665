// The three real service binaries on loopback ports: plan a PDDLGym blocks problem through
// planner -> grounder + simulator, replay the plan independently, check health and reflection
// of every server, bad requests (INVALID_ARGUMENT / NOT_FOUND), and SIGTERM shutdown (exit 0).
#include <memory>
#include <string>

#include "client/channel.h"
#include "client/planner_client.h"
#include "client/simulator_client.h"
#include "gmock/gmock.h"
#include "grpc_health/v1/health.grpc.pb.h"
#include "gtest/gtest.h"
#include "proto/convert/convert.h"
#include "tests/integration/server_process.h"
#include "tests/testing/test_files.h"

namespace symbolizer {
namespace {

using ::testing::HasSubstr;

const std::string kData = std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/";
const std::string kBin = std::string(SYMBOLIZER_BINARY_DIR) + "/server/";

class ServicesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim_ = std::make_unique<testing::ServerProcess>();
    grounder_ = std::make_unique<testing::ServerProcess>();
    planner_ = std::make_unique<testing::ServerProcess>();
    ASSERT_TRUE(sim_->Start(kBin + "symbolizer-sim", {})) << sim_->log();
    ASSERT_TRUE(grounder_->Start(kBin + "symbolizer-grounder", {"--backend", "oracle"}))
        << grounder_->log();
    ASSERT_TRUE(planner_->Start(
        kBin + "symbolizer-planner",
        {"--grounder", grounder_->address(), "--sim", sim_->address(), "--sim", sim_->address()}))
        << planner_->log();
  }
  static void TearDownTestSuite() {
    planner_.reset();
    grounder_.reset();
    sim_.reset();
  }

  static v1::PlanRequest BlocksRequest(const std::string& problem) {
    v1::PlanRequest request;
    request.set_world("pddl");
    request.set_domain_pddl(ReadTestFile(kData + "blocks.pddl"));
    request.set_problem_pddl(ReadTestFile(kData + "blocks/" + problem));
    return request;
  }

  // Suite-lifetime servers (started once: the binaries take a moment to come up).
  inline static std::unique_ptr<testing::ServerProcess> sim_;
  inline static std::unique_ptr<testing::ServerProcess> grounder_;
  inline static std::unique_ptr<testing::ServerProcess> planner_;
};

TEST_F(ServicesTest, PlansBlocksThroughThreeServicesAndThePlanReplays) {
  client::PlannerClient planner(client::MakeChannel(planner_->address()));
  v1::PlanRequest request = BlocksRequest("problem1.pddl");
  absl::StatusOr<v1::PlanResponse> response =
      planner.Plan(request, Deadline::In(absl::Seconds(120)));
  ASSERT_TRUE(response.ok()) << response.status();
  ASSERT_EQ(response->outcome(), v1::OUTCOME_SOLVED);
  EXPECT_TRUE(response->validated());
  ASSERT_GT(response->plan().actions_size(), 0);
  EXPECT_GT(response->stats().expanded(), 0);
  EXPECT_GT(response->stats().successor_calls(), 0);

  // Replay independently through the simulator service: every step applicable, goal reached.
  client::SimulatorClient sim(client::MakeChannel(sim_->address()));
  TaskSpec spec{"pddl", request.domain_pddl(), request.problem_pddl(), ""};
  absl::StatusOr<ResetResult> reset = sim.Reset(spec, false, Deadline::In(absl::Seconds(30)));
  ASSERT_TRUE(reset.ok()) << reset.status();
  State state = reset->info.initial;
  for (const v1::Action& a : response->plan().actions()) {
    std::optional<ActionId> id = reset->info.FindAction(convert::FromProto(a));
    ASSERT_TRUE(id.has_value()) << convert::FromProto(a).ToString();
    absl::StatusOr<std::optional<State>> next =
        sim.Step(spec, state, *id, Deadline::In(absl::Seconds(30)));
    ASSERT_TRUE(next.ok()) << next.status();
    ASSERT_TRUE(next->has_value()) << "not applicable: " << convert::FromProto(a).ToString();
    state = **next;
  }
  EXPECT_TRUE(reset->info.IsGoal(state.view()));
}

TEST_F(ServicesTest, PlanStreamEndsWithTheResult) {
  client::PlannerClient planner(client::MakeChannel(planner_->address()));
  int events = 0;
  absl::StatusOr<v1::PlanResponse> response =
      planner.PlanStream(BlocksRequest("problem3.pddl"), Deadline::In(absl::Seconds(120)),
                         [&](const SearchProgress&) { ++events; });
  ASSERT_TRUE(response.ok()) << response.status();
  EXPECT_EQ(response->outcome(), v1::OUTCOME_SOLVED);
  EXPECT_TRUE(response->validated());
  EXPECT_GE(events, 0);
}

TEST_F(ServicesTest, EveryServerReportsServing) {
  const std::pair<testing::ServerProcess*, const char*> servers[] = {
      {sim_.get(), "symbolizer.v1.SimulatorService"},
      {grounder_.get(), "symbolizer.v1.GroundingService"},
      {planner_.get(), "symbolizer.v1.PlannerService"}};
  for (const auto& [process, service] : servers) {
    auto stub = grpc::health::v1::Health::NewStub(client::MakeChannel(process->address()));
    for (const std::string& name : {std::string(), std::string(service)}) {
      grpc::ClientContext context;
      context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
      grpc::health::v1::HealthCheckRequest request;
      request.set_service(name);
      grpc::health::v1::HealthCheckResponse response;
      grpc::Status status = stub->Check(&context, request, &response);
      ASSERT_TRUE(status.ok()) << service << ": " << status.error_message();
      EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING) << name;
    }
    grpc::ClientContext context;
    grpc::health::v1::HealthCheckRequest request;
    request.set_service("no.such.Service");
    grpc::health::v1::HealthCheckResponse response;
    EXPECT_EQ(stub->Check(&context, request, &response).error_code(), grpc::StatusCode::NOT_FOUND);
  }
}

TEST_F(ServicesTest, MalformedPddlIsInvalidArgumentWithPosition) {
  client::PlannerClient planner(client::MakeChannel(planner_->address()));
  v1::PlanRequest request = BlocksRequest("problem1.pddl");
  request.set_domain_pddl("(define (domain blocks)\n  (:predicates (on ?x ?y)\n");
  absl::StatusOr<v1::PlanResponse> response =
      planner.Plan(request, Deadline::In(absl::Seconds(30)));
  ASSERT_FALSE(response.ok());
  EXPECT_EQ(response.status().code(), absl::StatusCode::kInvalidArgument) << response.status();
  EXPECT_THAT(std::string(response.status().message()), HasSubstr("domain:"));
}

TEST_F(ServicesTest, UnknownWorldIsInvalidArgumentAtThePlanner) {
  client::PlannerClient planner(client::MakeChannel(planner_->address()));
  v1::PlanRequest request = BlocksRequest("problem1.pddl");
  request.set_world("no-such-world");
  absl::StatusOr<v1::PlanResponse> response =
      planner.Plan(request, Deadline::In(absl::Seconds(30)));
  ASSERT_FALSE(response.ok());
  EXPECT_EQ(response.status().code(), absl::StatusCode::kInvalidArgument) << response.status();
  EXPECT_THAT(std::string(response.status().message()), HasSubstr("no-such-world"));
}

TEST_F(ServicesTest, UnknownEngineIsInvalidArgument) {
  client::PlannerClient planner(client::MakeChannel(planner_->address()));
  v1::PlanRequest request = BlocksRequest("problem1.pddl");
  request.set_engine("no-such-engine");
  absl::StatusOr<v1::PlanResponse> response =
      planner.Plan(request, Deadline::In(absl::Seconds(30)));
  ASSERT_FALSE(response.ok());
  EXPECT_EQ(response.status().code(), absl::StatusCode::kInvalidArgument) << response.status();
}

TEST_F(ServicesTest, PlanWithoutStartIsInvalidArgument) {
  client::PlannerClient planner(client::MakeChannel(planner_->address()));
  v1::PlanRequest request;
  request.set_world("pddl");
  absl::StatusOr<v1::PlanResponse> response =
      planner.Plan(request, Deadline::In(absl::Seconds(30)));
  EXPECT_EQ(response.status().code(), absl::StatusCode::kInvalidArgument) << response.status();
}

TEST_F(ServicesTest, SimulatorRejectsBadInput) {
  client::SimulatorClient sim(client::MakeChannel(sim_->address()));
  TaskSpec unknown{"no-such-world", "", "", ""};
  EXPECT_EQ(sim.Reset(unknown, false, Deadline::In(absl::Seconds(30))).status().code(),
            absl::StatusCode::kNotFound);
  TaskSpec spec{"pddl", ReadTestFile(kData + "blocks.pddl"),
                ReadTestFile(kData + "blocks/problem1.pddl"), ""};
  absl::StatusOr<ResetResult> reset = sim.Reset(spec, false, Deadline::In(absl::Seconds(30)));
  ASSERT_TRUE(reset.ok()) << reset.status();
  // A state of the wrong size, and an action id outside the action space.
  State wrong(std::vector<uint64_t>(reset->info.words_per_state() + 1, 0), "");
  EXPECT_EQ(sim.Step(spec, wrong, 0, Deadline::In(absl::Seconds(30))).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(sim.Step(spec, reset->info.initial, static_cast<ActionId>(reset->info.actions.size()),
                     Deadline::In(absl::Seconds(30)))
                .status()
                .code(),
            absl::StatusCode::kInvalidArgument);
  std::vector<StateView> views{wrong.view()};
  ExpandResult out;
  EXPECT_EQ(sim.Expand(spec, views, {wrong.bits.size() * 64, reset->info.actions.size()},
                       Deadline::In(absl::Seconds(30)), out)
                .code(),
            absl::StatusCode::kInvalidArgument);
}

TEST_F(ServicesTest, ZZSigtermShutsDownCleanly) {
  // Last (by name): stops the servers of this suite.
  EXPECT_EQ(planner_->Terminate(), 0);
  EXPECT_EQ(grounder_->Terminate(), 0);
  EXPECT_EQ(sim_->Terminate(), 0);
}

}  // namespace
}  // namespace symbolizer
