// Discovery over the real binaries on loopback: ListWorlds publishes each world's built-in
// domain, and a client that takes a problem's start from it (a symbolic state, or the rendered
// image of the scene) plans with an empty domain_pddl; a world without one is refused with a
// reason. GroundingService.Describe says which backend, provider, endpoint and model a grounder
// uses (never its key), the same from the grounder and through a planner's port, and the VLM
// requests the grounder then sends go where Describe said, for the model it named.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/channel.h"
#include "client/grounding_client.h"
#include "client/planner_client.h"
#include "client/simulator_client.h"
#include "core/pddl/pddl.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "proto/convert/convert.h"
#include "symbolizer/v1/grounding.grpc.pb.h"
#include "symbolizer/v1/simulator.grpc.pb.h"
#include "tests/integration/server_process.h"
#include "tests/testing/fake_vlm_server.h"
#include "tests/testing/test_files.h"

namespace symbolizer {
namespace {

const std::string kData = std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/";
const std::string kBin = std::string(SYMBOLIZER_BINARY_DIR) + "/server/";

Deadline Soon() { return Deadline::In(absl::Seconds(60)); }

class DiscoveryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(sim_.Start(kBin + "symbolizer-sim", {})) << sim_.log();
    ASSERT_TRUE(oracle_.Start(kBin + "symbolizer-grounder", {"--backend", "oracle"}))
        << oracle_.log();
    StartPlanner(planner_, oracle_.address());
  }
  void StartPlanner(testing::ServerProcess& planner, const std::string& grounder) {
    ASSERT_TRUE(planner.Start(
        kBin + "symbolizer-planner",
        {"--grounder", grounder, "--sim", sim_.address(), "--upstream_wait_seconds", "0"}))
        << planner.log();
  }
  // World `name` as the simulator publishes it.
  v1::WorldInfo World(const std::string& name) {
    auto stub = v1::SimulatorService::NewStub(client::MakeChannel(sim_.address()));
    grpc::ClientContext context;
    v1::ListWorldsResponse response;
    EXPECT_TRUE(stub->ListWorlds(&context, v1::ListWorldsRequest(), &response).ok());
    for (const v1::WorldInfo& w : response.worlds()) {
      if (w.name() == name) return w;
    }
    ADD_FAILURE() << "no world " << name;
    return {};
  }

  testing::ServerProcess sim_, oracle_, planner_;
};

TEST_F(DiscoveryTest, EveryWorldButPddlPublishesItsBuiltInDomain) {
  auto stub = v1::SimulatorService::NewStub(client::MakeChannel(sim_.address()));
  grpc::ClientContext context;
  v1::ListWorldsResponse response;
  ASSERT_TRUE(stub->ListWorlds(&context, v1::ListWorldsRequest(), &response).ok());
  ASSERT_GT(response.worlds_size(), 1);
  for (const v1::WorldInfo& w : response.worlds()) {
    if (w.name() == "pddl") {
      EXPECT_EQ(w.domain_pddl(), "");
      continue;
    }
    EXPECT_TRUE(pddl::ParseDomain(w.domain_pddl()).ok()) << w.name() << ":\n" << w.domain_pddl();
  }
  // sprite-blocks plans with PDDLGym's blocks.pddl, verbatim.
  EXPECT_EQ(World("sprite-blocks").domain_pddl(), ReadTestFile(kData + "blocks.pddl"));
}

TEST_F(DiscoveryTest, StartsWithoutAProblemPlanWithTheWorldsBuiltInDomain) {
  // The client reads the world's domain to write its start state; the request carries none.
  const std::string domain_text = World("sprite-blocks").domain_pddl();
  absl::StatusOr<pddl::Domain> domain = pddl::ParseDomain(domain_text);
  ASSERT_TRUE(domain.ok()) << domain.status();
  const std::string problem_text = ReadTestFile(kData + "blocks/problem1.pddl");
  absl::StatusOr<pddl::Problem> problem = pddl::ParseProblem(problem_text, *domain);
  ASSERT_TRUE(problem.ok()) << problem.status();
  std::optional<std::vector<Atom>> goal = problem->GoalLiterals();
  ASSERT_TRUE(goal.has_value());

  v1::PlanRequest symbolic;
  symbolic.set_world("sprite-blocks");
  convert::ToProtoList(problem->objects, symbolic.mutable_symbolic()->mutable_objects());
  convert::ToProtoList(problem->init, symbolic.mutable_symbolic()->mutable_atoms());
  convert::ToProtoList(*goal, symbolic.mutable_goal_atoms()->mutable_literals());

  // The same scene as a robot would see it: the simulator's image of the initial state.
  client::SimulatorClient simulator(client::MakeChannel(sim_.address()));
  const TaskSpec spec{"sprite-blocks", "", problem_text, ""};
  absl::StatusOr<ResetResult> reset = simulator.Reset(spec, /*render=*/false, Soon());
  ASSERT_TRUE(reset.ok()) << reset.status();
  absl::StatusOr<Observation> image =
      simulator.Render(spec, reset->info.initial, client::RenderSettings{}, Soon());
  ASSERT_TRUE(image.ok()) << image.status();
  ASSERT_FALSE(image->image.empty());
  v1::PlanRequest observed;
  observed.set_world("sprite-blocks");
  convert::ToProto(*image, observed.mutable_observation());
  *observed.mutable_goal_atoms() = symbolic.goal_atoms();

  client::PlannerClient planner(client::MakeChannel(planner_.address()));
  for (const v1::PlanRequest* request : {&symbolic, &observed}) {
    ASSERT_TRUE(request->domain_pddl().empty());
    absl::StatusOr<v1::PlanResponse> response = planner.Plan(*request, Soon());
    ASSERT_TRUE(response.ok()) << response.status();
    EXPECT_EQ(response->outcome(), v1::OUTCOME_SOLVED);
    EXPECT_TRUE(response->validated());
    EXPECT_GT(response->plan().actions_size(), 0);
  }

  // World pddl has no domain of its own to fall back on; an unknown world is a bad argument of
  // the request (as for every Plan).
  v1::PlanRequest without = symbolic;
  without.set_world("pddl");
  absl::StatusOr<v1::PlanResponse> refused = planner.Plan(without, Soon());
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument) << refused.status();
  EXPECT_NE(refused.status().message().find("'pddl' has no built-in domain"), std::string::npos)
      << refused.status();
  without.set_world("no-such-world");
  absl::StatusOr<v1::PlanResponse> unknown = planner.Plan(without, Soon());
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kInvalidArgument) << unknown.status();
  EXPECT_NE(unknown.status().message().find("unknown world 'no-such-world'"), std::string::npos);
}

TEST_F(DiscoveryTest, DescribeSaysWhatTheGrounderUsesDirectlyAndThroughThePlanner) {
  // A VLM endpoint that refuses every request: Describe must not need it, and the one request
  // a grounding call makes shows where the grounder really sends its requests.
  testing::FakeVlmServer vlm([](const testing::ReceivedRequest&) {
    return testing::FakeResponse{
        400, {}, R"({"error": {"message": "test refuses", "type": "invalid_request_error"}})"};
  });
  const std::string dir = absl::StrCat(::testing::TempDir(), "/discovery_", getpid());
  std::filesystem::create_directories(dir);
  const std::string secret = "sk-discovery-secret";
  std::ofstream(dir + "/key") << secret << "\n";
  testing::ServerProcess grounder, planner;
  ASSERT_TRUE(grounder.Start(
      kBin + "symbolizer-grounder",
      {"--backend", "vlm", "--vlm_provider", "openai", "--vlm_base_url", vlm.url() + "/v1",
       "--vlm_model", "fake-vlm-7b", "--vlm_api_key_file", dir + "/key", "--vlm_max_retries", "0"}))
      << grounder.log();
  StartPlanner(planner, grounder.address());

  for (const std::string& address : {grounder.address(), planner.address()}) {
    auto stub = v1::GroundingService::NewStub(client::MakeChannel(address));
    grpc::ClientContext context;
    v1::DescribeGrounderResponse response;
    ASSERT_TRUE(stub->Describe(&context, v1::DescribeGrounderRequest(), &response).ok());
    EXPECT_EQ(response.backend(), "vlm") << address;
    EXPECT_EQ(response.provider(), "openai");
    EXPECT_EQ(response.model(), "fake-vlm-7b");
    EXPECT_EQ(response.base_url(), vlm.url() + "/v1");
    EXPECT_EQ(response.SerializeAsString().find(secret), std::string::npos);
  }
  EXPECT_EQ(vlm.request_count(), 0) << "Describe called the model";

  absl::StatusOr<pddl::Domain> domain = pddl::ParseDomain(ReadTestFile(kData + "blocks.pddl"));
  ASSERT_TRUE(domain.ok()) << domain.status();
  client::GroundingClient through_planner(client::MakeChannel(planner.address()));
  absl::StatusOr<GroundedGoal> goal =
      through_planner.GroundGoal(domain->vocabulary(), {Object{"a", "block"}, Object{"b", "block"}},
                                 "put a on b", Observation{}, Soon());
  EXPECT_FALSE(goal.ok()) << "the fake endpoint refuses every request";
  ASSERT_EQ(vlm.request_count(), 1);
  const testing::ReceivedRequest sent = vlm.requests().front();
  EXPECT_EQ(sent.path, "/v1/chat/completions");
  EXPECT_EQ(sent.Header("authorization"), "Bearer " + secret);
  nlohmann::json body = nlohmann::json::parse(sent.body, nullptr, false);
  ASSERT_TRUE(body.is_object()) << sent.body;
  EXPECT_EQ(body.value("model", ""), "fake-vlm-7b");

  // The oracle names only its backend; a planner whose grounder is gone says so.
  client::GroundingClient oracle(client::MakeChannel(oracle_.address()));
  absl::StatusOr<GrounderDescription> described = oracle.Describe(Soon());
  ASSERT_TRUE(described.ok()) << described.status();
  EXPECT_EQ(described->backend, "oracle");
  EXPECT_EQ(described->model, "");
  grounder.Kill();
  absl::StatusOr<GrounderDescription> gone =
      through_planner.Describe(Deadline::In(absl::Seconds(10)));
  ASSERT_FALSE(gone.ok());
  EXPECT_EQ(gone.status().code(), absl::StatusCode::kUnavailable) << gone.status();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace symbolizer
