// The three services in one process (EmbeddedServices, the CLI's default), over real loopback
// gRPC: remote Expand is byte-identical to in-process Expand, a plan through the in-process
// simulator sends no Expand RPC and equals the plan through remote replicas, symbolic starts and
// goal atoms plan, budgets end as outcomes (the planner's own memory bound too), and engines
// are listed.
#include "tests/testing/embedded.h"

#include <algorithm>
#include <string>

#include "client/channel.h"
#include "client/planner_client.h"
#include "client/remote_simulator.h"
#include "client/simulator_client.h"
#include "gtest/gtest.h"
#include "prometheus/metric_family.h"
#include "proto/convert/convert.h"
#include "server/common/memory.h"
#include "server/common/metrics.h"
#include "server/embedded/embedded_services.h"
#include "sim/simulator.h"
#include "tests/testing/metrics.h"
#include "tests/testing/test_files.h"

namespace symbolizer {
namespace {

const std::string kData = std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/";

TaskSpec BlocksSpec(const std::string& problem) {
  return TaskSpec{"pddl", ReadTestFile(kData + "blocks.pddl"),
                  ReadTestFile(kData + "blocks/" + problem), ""};
}

class EmbeddedTest : public ::testing::Test {
 protected:
  void SetUp() override {
    services_ = testing::StartEmbedded();
    ASSERT_NE(services_, nullptr);
  }
  std::unique_ptr<server::EmbeddedServices> services_;
};

TEST_F(EmbeddedTest, RemoteExpandMatchesInProcessExpand) {
  sim::WorldRegistry registry;
  sim::RegisterBuiltinWorlds(registry);
  sim::Simulator local(registry);
  const TaskSpec spec = BlocksSpec("problem5.pddl");
  absl::StatusOr<ResetResult> reset = local.Reset(spec, false, Deadline::Infinite());
  ASSERT_TRUE(reset.ok()) << reset.status();
  const TaskInfo& info = reset->info;

  // Two layers of states: the initial state, then all its successors, expanded in one batch.
  absl::StatusOr<std::unique_ptr<SuccessorGenerator>> in_process =
      local.Successors(spec, Deadline::Infinite(), nullptr);
  ASSERT_TRUE(in_process.ok());
  std::vector<StateView> first{info.initial.view()};
  ExpandResult layer1;
  ASSERT_TRUE((*in_process)->Expand(first, layer1).ok());
  ASSERT_GT(layer1.num_successors(), 0u);
  std::vector<StateView> batch;
  for (size_t j = 0; j < layer1.num_successors(); ++j) batch.push_back(layer1.successor(j));
  ExpandResult expected;
  ASSERT_TRUE((*in_process)->Expand(batch, expected).ok());

  absl::StatusOr<std::unique_ptr<client::RemoteSimulator>> remote =
      client::RemoteSimulator::Connect({services_->simulator_address()});
  ASSERT_TRUE(remote.ok());
  absl::StatusOr<std::unique_ptr<SuccessorGenerator>> over_rpc =
      (*remote)->Successors(spec, Deadline::In(absl::Seconds(30)), nullptr);
  ASSERT_TRUE(over_rpc.ok()) << over_rpc.status();
  EXPECT_GE((*over_rpc)->preferred_batch(), 16u);
  ExpandResult got;
  ASSERT_TRUE((*over_rpc)->Expand(batch, got).ok());
  EXPECT_EQ(got.words_per_state, expected.words_per_state);
  EXPECT_EQ(got.begin, expected.begin);
  EXPECT_EQ(got.action, expected.action);
  EXPECT_EQ(got.bits, expected.bits);
  EXPECT_EQ(got.snapshots, expected.snapshots);
}

// Expand RPCs the simulator service of `services` has answered.
double ExpandRpcs(const server::EmbeddedServices& services) {
  return testing::MetricValue(services.metrics(), "grpc_server_call_duration_seconds",
                              {{"grpc_method", "symbolizer.v1.SimulatorService/Expand"}});
}

TEST_F(EmbeddedTest, InProcessSimulatorPlansLikeRemoteReplicasWithoutExpandRpcs) {
  // The same embedded planner, but over two simulator replicas reached by gRPC (this fixture's
  // simulator, twice): the fan-out path.
  server::EmbeddedOptions over_grpc;
  over_grpc.sim_addresses = {services_->simulator_address(), services_->simulator_address()};
  absl::StatusOr<std::unique_ptr<server::EmbeddedServices>> remote =
      server::EmbeddedServices::Start(over_grpc);
  ASSERT_TRUE(remote.ok()) << remote.status();

  for (const char* engine : {"gbfs", "astar", "bfws", "symbolizer"}) {
    SCOPED_TRACE(engine);
    const TaskSpec spec = BlocksSpec("problem5.pddl");
    PlanRequest request;
    request.domain_pddl = spec.domain_pddl;
    request.problem_pddl = spec.problem_pddl;
    request.engine = engine;
    client::PlannerClient in_process(client::MakeChannel(services_->planner_address()));
    client::PlannerClient fanned_out(client::MakeChannel((*remote)->planner_address()));

    const double expand_rpcs_before = ExpandRpcs(*services_);
    absl::StatusOr<PlanResult> a =
        in_process.Plan(request, Budget(), Deadline::In(absl::Seconds(60)));
    ASSERT_TRUE(a.ok()) << a.status();
    EXPECT_EQ(ExpandRpcs(*services_), expand_rpcs_before) << "the in-process path sent Expand RPCs";

    absl::StatusOr<PlanResult> b =
        fanned_out.Plan(request, Budget(), Deadline::In(absl::Seconds(60)));
    ASSERT_TRUE(b.ok()) << b.status();
    EXPECT_GT(ExpandRpcs(*services_), expand_rpcs_before) << "the remote path sent no Expand RPC";

    EXPECT_EQ(a->outcome, SearchOutcome::kSolved);
    EXPECT_TRUE(a->validated);
    EXPECT_EQ(a->outcome, b->outcome);
    EXPECT_EQ(a->plan, b->plan);
    EXPECT_EQ(a->stats.expanded, b->stats.expanded);
    EXPECT_EQ(a->stats.generated, b->stats.generated);
    EXPECT_EQ(a->stats.successor_calls, b->stats.successor_calls);
    EXPECT_EQ(a->stats.stored_states, b->stats.stored_states);
  }
}

TEST_F(EmbeddedTest, CancelledSearchStopsWithCancelled) {
  absl::StatusOr<std::unique_ptr<client::RemoteSimulator>> remote =
      client::RemoteSimulator::Connect({services_->simulator_address()});
  ASSERT_TRUE(remote.ok());
  const TaskSpec spec = BlocksSpec("problem1.pddl");
  ASSERT_TRUE((*remote)->Reset(spec, false, Deadline::In(absl::Seconds(30))).ok());
  CancellationFlag cancel;
  absl::StatusOr<std::unique_ptr<SuccessorGenerator>> successors =
      (*remote)->Successors(spec, Deadline::In(absl::Seconds(30)), &cancel);
  ASSERT_TRUE(successors.ok());
  cancel.Cancel();
  absl::StatusOr<ResetResult> reset = (*remote)->Reset(spec, false, Deadline::Infinite());
  ASSERT_TRUE(reset.ok());
  std::vector<StateView> states{reset->info.initial.view()};
  ExpandResult out;
  EXPECT_EQ((*successors)->Expand(states, out).code(), absl::StatusCode::kCancelled);
}

TEST_F(EmbeddedTest, PlansFromASymbolicStartWithGoalAtoms) {
  sim::WorldRegistry registry;
  sim::RegisterBuiltinWorlds(registry);
  sim::Simulator local(registry);
  const TaskSpec spec = BlocksSpec("problem3.pddl");
  absl::StatusOr<ResetResult> reset = local.Reset(spec, false, Deadline::Infinite());
  ASSERT_TRUE(reset.ok()) << reset.status();

  PlanRequest request;
  request.world = "pddl";
  request.domain_pddl = spec.domain_pddl;
  request.objects = reset->info.objects;
  request.init = reset->info.AtomsOf(reset->info.initial.view());
  request.goal = reset->info.GoalAtoms();
  client::PlannerClient planner(client::MakeChannel(services_->planner_address()));
  absl::StatusOr<PlanResult> result =
      planner.Plan(request, Budget(), Deadline::In(absl::Seconds(120)));
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->outcome, SearchOutcome::kSolved);
  EXPECT_TRUE(result->validated);
  EXPECT_FALSE(result->plan.empty());
  EXPECT_EQ(result->goal.size(), request.goal.size());
  EXPECT_TRUE(result->trajectory.empty());  // only on request: it grows with the plan

  // The predicted state after every step, on request; the goal holds in the last one.
  request.include_trajectory = true;
  absl::StatusOr<PlanResult> with =
      planner.Plan(request, Budget(), Deadline::In(absl::Seconds(120)));
  ASSERT_TRUE(with.ok()) << with.status();
  ASSERT_EQ(with->trajectory.size(), with->plan.size());
  for (const Atom& literal : request.goal) {
    const bool holds = std::find(with->trajectory.back().begin(), with->trajectory.back().end(),
                                 literal.Positive()) != with->trajectory.back().end();
    EXPECT_EQ(holds, !literal.negated) << literal.ToString();
  }
}

TEST_F(EmbeddedTest, ExpansionBudgetIsAnOutcomeNotAnError) {
  const TaskSpec spec = BlocksSpec("problem5.pddl");
  PlanRequest request;
  request.domain_pddl = spec.domain_pddl;
  request.problem_pddl = spec.problem_pddl;
  Budget budget;
  budget.max_expansions = 1;
  client::PlannerClient planner(client::MakeChannel(services_->planner_address()));
  absl::StatusOr<PlanResult> result =
      planner.Plan(request, budget, Deadline::In(absl::Seconds(120)));
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->outcome, SearchOutcome::kBudgetExhausted);
  EXPECT_TRUE(result->plan.empty());
  EXPECT_LE(result->stats.expanded, 1);
}

// The planner holds every plan to its own memory bound (PlannerServiceOptions): a request with no
// bound of its own stops there, a request with a tighter one at its own, and the default is a
// share of the machine's memory, not none.
TEST(EmbeddedMemoryTest, ThePlannerBoundsEverySearchsMemory) {
  constexpr int64_t kMiB = int64_t{1} << 20;
  constexpr int64_t kSlack = 16 * kMiB;  // the budget is checked with the clock
  server::EmbeddedOptions options;
  options.planner.max_plan_memory_bytes = 64 * kMiB;
  std::unique_ptr<server::EmbeddedServices> services = testing::StartEmbedded(options);
  ASSERT_NE(services, nullptr);
  PlanRequest request;  // A* on blocks_medium/problem10 stores gigabytes without a bound
  request.domain_pddl = ReadTestFile(kData + "blocks_medium.pddl");
  request.problem_pddl = ReadTestFile(kData + "blocks_medium/problem10.pddl");
  request.engine = "astar";
  client::PlannerClient planner(client::MakeChannel(services->planner_address()));
  for (const int64_t own : {int64_t{0}, 32 * kMiB, 512 * kMiB}) {
    Budget budget;
    budget.max_memory_bytes = own;
    absl::StatusOr<PlanResult> result =
        planner.Plan(request, budget, Deadline::In(absl::Seconds(120)));
    ASSERT_TRUE(result.ok()) << result.status();
    EXPECT_EQ(result->outcome, SearchOutcome::kBudgetExhausted) << own;
    const int64_t bound = own > 0 && own < 64 * kMiB ? own : 64 * kMiB;
    EXPECT_GT(result->stats.peak_memory_bytes, bound / 2) << own;
    EXPECT_LE(result->stats.peak_memory_bytes, bound + kSlack) << own;
  }
  EXPECT_GT(server::SearchMemoryBound(-1, 4), 0);
  EXPECT_EQ(server::SearchMemoryBound(-1, 4), server::UsableMemoryBytes() / 8);
  EXPECT_EQ(server::SearchMemoryBound(0, 4), 0);
  EXPECT_EQ(server::SearchMemoryBound(5 * kMiB, 4), 5 * kMiB);
}

TEST_F(EmbeddedTest, ListsEnginesAndWorlds) {
  client::PlannerClient planner(client::MakeChannel(services_->planner_address()));
  absl::StatusOr<std::vector<EngineInfo>> engines = planner.ListEngines(Deadline::Infinite());
  ASSERT_TRUE(engines.ok()) << engines.status();
  bool has_default = false;
  for (const EngineInfo& e : *engines) has_default |= e.name == kDefaultEngine;
  EXPECT_TRUE(has_default);

  client::SimulatorClient sim(client::MakeChannel(services_->simulator_address()));
  absl::StatusOr<std::vector<client::WorldDescription>> worlds =
      sim.ListWorlds(Deadline::Infinite());
  ASSERT_TRUE(worlds.ok()) << worlds.status();
  bool has_pddl = false;
  for (const auto& w : *worlds) has_pddl |= w.name == "pddl";
  EXPECT_TRUE(has_pddl);
}

TEST_F(EmbeddedTest, ExpiredDeadlineIsDeadlineExceeded) {
  const TaskSpec spec = BlocksSpec("problem1.pddl");
  PlanRequest request;
  request.domain_pddl = spec.domain_pddl;
  request.problem_pddl = spec.problem_pddl;
  client::PlannerClient planner(client::MakeChannel(services_->planner_address()));
  absl::StatusOr<PlanResult> result =
      planner.Plan(request, Budget(), Deadline::In(absl::Microseconds(1)));
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), absl::StatusCode::kDeadlineExceeded) << result.status();
}

}  // namespace
}  // namespace symbolizer
