// The RPC observer and the metrics endpoint on real loopback servers: simulator, oracle
// grounder and planner wired over gRPC as in a deployment, with the planner's runner serving
// /metrics. After real Plan calls it scrapes /metrics over HTTP and checks the named series
// (counts by code, latency histograms, planner and simulator counters) with nonzero values,
// checks the JSON log lines (request id from the client, carried into the planner's child calls,
// and a fresh one when the client sends none) and the id echoed in the response metadata.
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/synchronization/mutex.h"
#include "client/channel.h"
#include "client/planner_client.h"
#include "client/remote_grounder.h"
#include "client/remote_simulator.h"
#include "core/grounding/grounder_factory.h"
#include "core/util/build_info.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "server/common/server_runner.h"
#include "server/grounding/grounding_service.h"
#include "server/planner/planner_service.h"
#include "server/simulator/simulator_service.h"
#include "sim/simulator.h"
#include "tests/testing/scrape.h"
#include "tests/testing/test_files.h"

namespace symbolizer {
namespace {

using nlohmann::json;

const std::string kData = std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/";

using testing::HttpGet;
using testing::SeriesValue;

class LogLines {
 public:
  server::RpcLogSink Sink() {
    return [this](absl::string_view line) {
      absl::MutexLock lock(&mu_);
      lines_.emplace_back(line);
    };
  }
  std::vector<json> Parsed() {
    absl::MutexLock lock(&mu_);
    std::vector<json> out;
    for (const std::string& l : lines_) out.push_back(json::parse(l));
    return out;
  }

 private:
  absl::Mutex mu_;
  std::vector<std::string> lines_;
};

class ObservabilityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sim::RegisterBuiltinWorlds(registry_);
    simulator_ = std::make_unique<sim::Simulator>(registry_);
    // Three processes' worth of servers, each with its own metrics, as deployed.
    sim_service_ = std::make_unique<server::SimulatorServiceImpl>(*simulator_, *sim_metrics_);
    sim_runner_ = Runner(sim_service_.get(), server::kSimulatorServiceName, sim_metrics_);

    absl::StatusOr<std::unique_ptr<Grounder>> grounder = MakeGrounder(GrounderConfig());
    ASSERT_TRUE(grounder.ok()) << grounder.status();
    grounder_ = *std::move(grounder);
    grounder_service_ = std::make_unique<server::GroundingServiceImpl>(
        *grounder_, *grounder_metrics_, server::DescribedAs({"oracle", "", "", "", {}}));
    grounder_runner_ =
        Runner(grounder_service_.get(), server::kGroundingServiceName, grounder_metrics_);

    absl::StatusOr<std::unique_ptr<client::RemoteSimulator>> remote =
        client::RemoteSimulator::Connect({sim_runner_->address()});
    ASSERT_TRUE(remote.ok()) << remote.status();
    remote_simulator_ = *std::move(remote);
    remote_grounder_ =
        std::make_unique<client::RemoteGrounder>(client::MakeChannel(grounder_runner_->address()));
    planner_service_ = std::make_unique<server::PlannerServiceImpl>(
        *remote_simulator_, *remote_grounder_, *planner_metrics_);
    planner_runner_ = Runner(planner_service_.get(), server::kPlannerServiceName, planner_metrics_);
    ASSERT_NE(planner_runner_->metrics_port(), 0);
    ASSERT_NE(sim_runner_->metrics_port(), 0);
  }

  std::unique_ptr<server::ServerRunner> Runner(grpc::Service* service, const char* name,
                                               std::shared_ptr<server::Metrics> metrics) {
    server::ServerOptions options;
    options.rpc_log = logs_.Sink();
    options.metrics_listen = "127.0.0.1:0";
    options.metrics = std::move(metrics);
    auto runner = std::make_unique<server::ServerRunner>(options);
    runner->AddService(service, name);
    absl::Status started = runner->Start();
    EXPECT_TRUE(started.ok()) << started;
    return runner;
  }

  PlanRequest BlocksRequest() {
    PlanRequest request;
    request.domain_pddl = ReadTestFile(kData + "blocks.pddl");
    request.problem_pddl = ReadTestFile(kData + "blocks/problem1.pddl");
    return request;
  }

  LogLines logs_;
  std::shared_ptr<server::Metrics> sim_metrics_ = std::make_shared<server::Metrics>();
  std::shared_ptr<server::Metrics> grounder_metrics_ = std::make_shared<server::Metrics>();
  std::shared_ptr<server::Metrics> planner_metrics_ = std::make_shared<server::Metrics>();
  sim::WorldRegistry registry_;
  std::unique_ptr<sim::Simulator> simulator_;
  std::unique_ptr<server::SimulatorServiceImpl> sim_service_;
  std::unique_ptr<server::ServerRunner> sim_runner_;
  std::unique_ptr<Grounder> grounder_;
  std::unique_ptr<server::GroundingServiceImpl> grounder_service_;
  std::unique_ptr<server::ServerRunner> grounder_runner_;
  std::unique_ptr<client::RemoteSimulator> remote_simulator_;
  std::unique_ptr<client::RemoteGrounder> remote_grounder_;
  std::unique_ptr<server::PlannerServiceImpl> planner_service_;
  std::unique_ptr<server::ServerRunner> planner_runner_;
};

TEST_F(ObservabilityTest, MetricsEndpointServesTheNamedSeries) {
  client::PlannerClient planner(client::MakeChannel(planner_runner_->address()));
  absl::StatusOr<PlanResult> solved =
      planner.Plan(BlocksRequest(), Budget(), Deadline::In(absl::Seconds(120)));
  ASSERT_TRUE(solved.ok()) << solved.status();
  ASSERT_EQ(solved->outcome, SearchOutcome::kSolved);
  PlanRequest bad = BlocksRequest();
  bad.world = "no-such-world";
  EXPECT_EQ(planner.Plan(bad, Budget(), Deadline::In(absl::Seconds(60))).status().code(),
            absl::StatusCode::kInvalidArgument);

  // gRPC's metric conventions: calls started, in flight, and their durations by method and
  // status.
  const std::string text = HttpGet(planner_runner_->metrics_port(), "/metrics");
  ASSERT_FALSE(text.empty());
  const std::string plan = R"(grpc_method="symbolizer.v1.PlannerService/Plan")";
  EXPECT_GE(SeriesValue(text, "grpc_server_call_started_total", {plan}), 2) << text;
  EXPECT_EQ(SeriesValue(text, "grpc_server_calls_in_flight", {plan}), 0);
  EXPECT_GE(
      SeriesValue(text, "grpc_server_call_duration_seconds_count", {plan, R"(grpc_status="OK")"}),
      1);
  EXPECT_GE(SeriesValue(text, "grpc_server_call_duration_seconds_count",
                        {plan, R"(grpc_status="INVALID_ARGUMENT")"}),
            1);
  EXPECT_GT(SeriesValue(text, "grpc_server_call_duration_seconds_sum", {plan}), 0);
  EXPECT_EQ(SeriesValue(text, "symbolizer_build_info",
                        {absl::StrCat(R"(build_type=")", kBuildType, R"(")"),
                         absl::StrCat(R"(version=")", kVersion, R"(")")}),
            1);
  EXPECT_GE(SeriesValue(text, "symbolizer_planner_plans_total", {R"(outcome="SOLVED")"}), 1);
  EXPECT_GE(SeriesValue(text, "symbolizer_planner_expansions_total"), solved->stats.expanded);
  EXPECT_GT(solved->stats.expanded, 0);
  EXPECT_GE(SeriesValue(text, "symbolizer_planner_successor_calls_total"),
            solved->stats.successor_calls);
  EXPECT_GE(SeriesValue(text, "symbolizer_auth_failures_total"), 0);
  // Each process exports its own series only: the planner's has no simulator or grounder
  // families and no calls it did not serve.
  EXPECT_EQ(SeriesValue(text, "symbolizer_sim_expanded_states_total"), -1);
  EXPECT_EQ(SeriesValue(text, "symbolizer_grounder_vlm_calls_total"), -1);
  EXPECT_EQ(SeriesValue(text, "grpc_server_call_started_total",
                        {R"(grpc_method="symbolizer.v1.SimulatorService/Expand")"}),
            -1);

  const std::string sim = HttpGet(sim_runner_->metrics_port(), "/metrics");
  EXPECT_GE(SeriesValue(sim, "grpc_server_call_started_total",
                        {R"(grpc_method="symbolizer.v1.SimulatorService/Expand")"}),
            1)
      << sim;
  EXPECT_GT(SeriesValue(sim, "symbolizer_sim_expanded_states_total"), 0);
  EXPECT_GT(SeriesValue(sim, "symbolizer_sim_successors_total"), 0);
  // The first batch of a task runs on a worker (its cost is not known yet); the plan's later,
  // cheap batches on the gRPC thread.
  EXPECT_GE(SeriesValue(sim, "symbolizer_sim_expand_calls_total", {R"(thread="worker")"}), 1)
      << sim;
  EXPECT_GE(SeriesValue(sim, "symbolizer_sim_expand_calls_total", {R"(thread="grpc")"}), 1) << sim;
  EXPECT_EQ(SeriesValue(sim, "symbolizer_planner_plans_total"), -1);

  const std::string grounding = HttpGet(grounder_runner_->metrics_port(), "/metrics");
  EXPECT_GE(
      SeriesValue(grounding, "grpc_server_call_duration_seconds_count", {R"(grpc_status="OK")"}),
      1);
  // Present from the start, so dashboards and alerts see them before the first VLM call.
  EXPECT_GE(SeriesValue(grounding, "symbolizer_grounder_vlm_calls_total"), 0);
  EXPECT_GE(SeriesValue(grounding, "symbolizer_grounder_cache_hits_total"), 0);
  EXPECT_GE(SeriesValue(grounding, "symbolizer_grounder_tokens_total", {R"(kind="prompt")"}), 0);
  EXPECT_EQ(HttpGet(planner_runner_->metrics_port(), "/nothing-here"), "");
}

TEST_F(ObservabilityTest, LogLinesCarryTheRequestIdIntoChildCalls) {
  client::PlannerClient planner(client::MakeChannel(planner_runner_->address()));
  absl::StatusOr<PlanResult> solved = planner.Plan(
      BlocksRequest(), Budget(), CallContext(Deadline::In(absl::Seconds(120)), "obs-test-42"));
  ASSERT_TRUE(solved.ok()) << solved.status();
  bool plan_logged = false, reset_logged = false, expand_logged = false, grounding_logged = false;
  for (const json& line : logs_.Parsed()) {
    if (line["request_id"] != "obs-test-42") continue;
    // (An Expand may be refused with FAILED_PRECONDITION until the replica knows the task key.)
    EXPECT_TRUE(absl::StartsWith(line["peer"].get<std::string>(), "ipv4:127.0.0.1:")) << line;
    EXPECT_GE(line["latency_ms"].get<double>(), 0) << line;
    EXPECT_TRUE(absl::EndsWith(line["time"].get<std::string>(), "Z")) << line;
    plan_logged |= line["service"] == "symbolizer.v1.PlannerService" && line["method"] == "Plan" &&
                   line["code"] == "OK";
    reset_logged |=
        line["service"] == "symbolizer.v1.SimulatorService" && line["method"] == "Reset";
    expand_logged |= line["service"] == "symbolizer.v1.SimulatorService" &&
                     line["method"] == "Expand" && line["code"] == "OK";
    grounding_logged |= line["service"] == "symbolizer.v1.GroundingService";
  }
  EXPECT_TRUE(plan_logged);
  EXPECT_TRUE(reset_logged);
  EXPECT_TRUE(expand_logged);  // the fan-out's sub-batches too
  EXPECT_TRUE(grounding_logged);
}

TEST_F(ObservabilityTest, RequestIdIsEchoedOrMadeUp) {
  auto stub = v1::PlannerService::NewStub(client::MakeChannel(planner_runner_->address()));
  auto echoed = [&](const std::string& sent) {
    grpc::ClientContext context;
    if (!sent.empty()) context.AddMetadata("x-request-id", sent);
    v1::ListEnginesResponse response;
    grpc::Status status = stub->ListEngines(&context, v1::ListEnginesRequest(), &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    auto it = context.GetServerInitialMetadata().find("x-request-id");
    return it == context.GetServerInitialMetadata().end()
               ? std::string()
               : std::string(it->second.data(), it->second.size());
  };
  EXPECT_EQ(echoed("client-chosen-7"), "client-chosen-7");
  const std::string made_up = echoed("");
  EXPECT_EQ(made_up.size(), 16u) << made_up;
  EXPECT_NE(made_up, echoed(""));
  // Not an id we repeat into logs and replies: replaced by a fresh one.
  const std::string replaced = echoed("bad id with spaces\"}");
  EXPECT_EQ(replaced.size(), 16u) << replaced;
  bool logged = false;
  for (const json& line : logs_.Parsed()) {
    logged |= line["method"] == "ListEngines" && line["request_id"] == made_up;
  }
  EXPECT_TRUE(logged);
}

TEST_F(ObservabilityTest, APlannerNearItsMemoryLimitRefusesNewPlans) {
  // Before: nothing but the search's own bound held a process's memory; six 100 MB reports took
  // the planner to 2.19 GB. Above 90 % of --max_memory_mb new work is refused at once.
  server::PlannerServiceOptions options;
  options.max_memory_bytes = 1 << 20;  // this test process holds far more than 1 MB
  server::PlannerServiceImpl full(*remote_simulator_, *remote_grounder_, *planner_metrics_,
                                  options);
  std::unique_ptr<server::ServerRunner> runner =
      Runner(&full, server::kPlannerServiceName, planner_metrics_);
  client::PlannerClient refused(client::MakeChannel(runner->address()));
  const absl::Status status =
      refused.Plan(BlocksRequest(), Budget(), Deadline::In(absl::Seconds(60))).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kResourceExhausted) << status;
  EXPECT_TRUE(absl::StrContains(status.message(), "near its limit of 1 MB (--max_memory_mb)"))
      << status;
  // The default limit is the machine's (or the container's): far from it, plans run.
  client::PlannerClient planner(client::MakeChannel(planner_runner_->address()));
  EXPECT_TRUE(planner.Plan(BlocksRequest(), Budget(), Deadline::In(absl::Seconds(60))).ok());
  runner->Shutdown();
}

}  // namespace
}  // namespace symbolizer
