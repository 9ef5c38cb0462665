// Search through a real simulator service on loopback (EmbeddedServices' gRPC server, reached by
// client::RemoteSimulator's Expand RPCs) against the same search in-process: for several engines
// and small instances the outcome, the plan and the expanded / generated / duplicate counts are
// identical, and the plan replays through the service's Step.
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "client/channel.h"
#include "client/remote_simulator.h"
#include "core/search/search.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "server/embedded/embedded_services.h"
#include "sim/generators/instance_generators.h"
#include "sim/simulator.h"
#include "symbolizer/v1/simulator.grpc.pb.h"
#include "tests/testing/embedded.h"
#include "tests/testing/test_files.h"

namespace symbolizer {
namespace {

const std::string kData = std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/";

struct Instance {
  std::string name;
  TaskSpec spec;
};

std::vector<Instance> Instances() {
  const std::string blocks = ReadTestFile(kData + "blocks.pddl");
  const std::string hanoi = ReadTestFile(kData + "hanoi.pddl");
  return {
      {"pddlgym/blocks/problem5",
       TaskSpec{"pddl", blocks, ReadTestFile(kData + "blocks/problem5.pddl"), ""}},
      {"pddlgym/hanoi/problem1",
       TaskSpec{"pddl", hanoi, ReadTestFile(kData + "hanoi/problem1.pddl"), ""}},
      {"gen-blocks-6-s3", TaskSpec{"pddl", blocks, *sim::GenerateBlocksProblem(6, 3), ""}},
      {"gen-hanoi-4", TaskSpec{"pddl", hanoi, *sim::GenerateHanoiProblem(4), ""}},
  };
}

// The in-process generator, asking for the same batch as the remote one: best-first engines
// expand the k best open nodes before seeing their children, so counts depend on the batch.
class SameBatch : public SuccessorGenerator {
 public:
  SameBatch(std::unique_ptr<SuccessorGenerator> inner, size_t batch)
      : inner_(std::move(inner)), batch_(batch) {}
  absl::Status Expand(absl::Span<const StateView> states, ExpandResult& out) override {
    return inner_->Expand(states, out);
  }
  size_t preferred_batch() const override { return batch_; }

 private:
  std::unique_ptr<SuccessorGenerator> inner_;
  size_t batch_;
};

class RemoteSearchTest : public ::testing::TestWithParam<size_t> {
 protected:
  void SetUp() override {
    services_ = testing::StartEmbedded();
    ASSERT_NE(services_, nullptr);
    sim::RegisterBuiltinWorlds(registry_);
    local_ = std::make_unique<sim::Simulator>(registry_);
  }

  std::unique_ptr<server::EmbeddedServices> services_;
  sim::WorldRegistry registry_;
  std::unique_ptr<sim::Simulator> local_;
};

TEST_P(RemoteSearchTest, RemoteSuccessorsGiveTheInProcessPlanAndCounts) {
  const size_t batch = GetParam();
  client::RemoteSimulatorOptions options;
  options.batch_size = batch;
  absl::StatusOr<std::unique_ptr<client::RemoteSimulator>> remote =
      client::RemoteSimulator::Connect({services_->simulator_address()}, options);
  ASSERT_TRUE(remote.ok()) << remote.status();
  const Deadline deadline = Deadline::In(absl::Seconds(120));
  int solved = 0;
  for (const Instance& inst : Instances()) {
    absl::StatusOr<ResetResult> reset = local_->Reset(inst.spec, false, deadline);
    ASSERT_TRUE(reset.ok()) << inst.name << ": " << reset.status();
    const TaskInfo& info = reset->info;
    for (const std::string engine : {"bfs", "astar", "gbfs", "symbolizer", "bfws", "siw"}) {
      SCOPED_TRACE(inst.name + " " + engine + " batch " + std::to_string(batch));
      SearchControl control;
      control.budget.max_expansions = 200'000;

      absl::StatusOr<std::unique_ptr<SuccessorGenerator>> local_successors =
          local_->Successors(inst.spec, deadline, nullptr);
      ASSERT_TRUE(local_successors.ok()) << local_successors.status();
      SameBatch in_process(std::move(*local_successors), batch);
      absl::StatusOr<SearchResult> want = RunSearch(engine, {}, info, in_process, control);
      ASSERT_TRUE(want.ok()) << want.status();

      absl::StatusOr<std::unique_ptr<SuccessorGenerator>> over_rpc =
          (*remote)->Successors(inst.spec, deadline, nullptr);
      ASSERT_TRUE(over_rpc.ok()) << over_rpc.status();
      ASSERT_EQ((*over_rpc)->preferred_batch(), batch);
      absl::StatusOr<SearchResult> got = RunSearch(engine, {}, info, **over_rpc, control);
      ASSERT_TRUE(got.ok()) << got.status();

      EXPECT_EQ(got->outcome, want->outcome);
      EXPECT_EQ(got->plan, want->plan);
      EXPECT_EQ(got->stats.expanded, want->stats.expanded);
      EXPECT_EQ(got->stats.generated, want->stats.generated);
      EXPECT_EQ(got->stats.duplicates, want->stats.duplicates);
      EXPECT_EQ(got->stats.stored_states, want->stats.stored_states);
      EXPECT_EQ(got->stats.successor_calls, want->stats.successor_calls);
      EXPECT_GT(got->stats.expanded, 0);
      if (engine != "siw") {
        // Complete engines within the budget on these instances; siw may be incomplete.
        ASSERT_EQ(got->outcome, SearchOutcome::kSolved);
      }
      if (got->outcome != SearchOutcome::kSolved) continue;
      ++solved;
      // The plan replays through the service.
      State s = info.initial;
      for (ActionId a : got->plan) {
        absl::StatusOr<std::optional<State>> next = (*remote)->Step(inst.spec, s, a, deadline);
        ASSERT_TRUE(next.ok()) << next.status();
        ASSERT_TRUE(next->has_value()) << "action " << a << " not applicable";
        s = std::move(**next);
      }
      EXPECT_TRUE(info.IsGoal(s.view()));
    }
  }
  EXPECT_GE(solved, 20);
}

INSTANTIATE_TEST_SUITE_P(Batches, RemoteSearchTest, ::testing::Values(size_t{1}, size_t{16}));

// The batch option fixes the states per Expand call, so one engine run is the same in-process
// and over one or two replicas (each call split into sub-batches spread over them).
TEST(BatchedRemoteSearch, SameRunInProcessAndOverOneOrTwoReplicas) {
  std::vector<std::unique_ptr<server::EmbeddedServices>> replicas;
  for (int i = 0; i < 2; ++i) {
    absl::StatusOr<std::unique_ptr<server::EmbeddedServices>> s =
        server::EmbeddedServices::Start(server::EmbeddedOptions());
    ASSERT_TRUE(s.ok()) << s.status();
    replicas.push_back(std::move(*s));
  }
  client::RemoteSimulatorOptions options;
  options.batch_size = 8;  // the generator's preference; the engines' batch option overrides it
  auto one = client::RemoteSimulator::Connect({replicas[0]->simulator_address()}, options);
  // Every call split, whatever it costs: these small tasks' batches would not be.
  options.split_by_cost = false;
  auto two = client::RemoteSimulator::Connect(
      {replicas[0]->simulator_address(), replicas[1]->simulator_address()}, options);
  ASSERT_TRUE(one.ok() && two.ok());
  sim::WorldRegistry registry;
  sim::RegisterBuiltinWorlds(registry);
  sim::Simulator local(registry);
  const Deadline deadline = Deadline::In(absl::Seconds(120));
  for (const Instance& inst : Instances()) {
    absl::StatusOr<ResetResult> reset = local.Reset(inst.spec, false, deadline);
    ASSERT_TRUE(reset.ok()) << reset.status();
    for (const std::string engine : {"gbfs", "astar", "symbolizer", "bfws", "anytime"}) {
      SCOPED_TRACE(inst.name + " " + engine);
      const EngineOptions batch = {{"batch", "48"}};
      SearchControl control;
      control.budget.max_expansions = 200'000;
      std::vector<SearchResult> runs;
      for (client::RemoteSimulator* source :
           {static_cast<client::RemoteSimulator*>(nullptr), one->get(), two->get()}) {
        absl::StatusOr<std::unique_ptr<SuccessorGenerator>> successors =
            source == nullptr ? local.Successors(inst.spec, deadline, nullptr)
                              : source->Successors(inst.spec, deadline, nullptr);
        ASSERT_TRUE(successors.ok()) << successors.status();
        absl::StatusOr<SearchResult> r =
            RunSearch(engine, batch, reset->info, **successors, control);
        ASSERT_TRUE(r.ok()) << r.status();
        ASSERT_EQ(r->outcome, SearchOutcome::kSolved);
        runs.push_back(std::move(*r));
      }
      for (const SearchResult& r : runs) {
        EXPECT_EQ(r.plan, runs[0].plan);
        EXPECT_EQ(r.stats.expanded, runs[0].stats.expanded);
        EXPECT_EQ(r.stats.generated, runs[0].stats.generated);
        EXPECT_EQ(r.stats.successor_calls, runs[0].stats.successor_calls);
        EXPECT_EQ(r.proven_optimal, runs[0].proven_optimal);
      }
    }
  }
}

// A batch is split only as far as the replicas' work outweighs the calls' overhead.
TEST(RemoteSimulatorSplit, SplitsOnlyAsFarAsItPays) {
  client::RemoteSimulatorOptions options;
  options.max_in_flight = 4;
  options.min_sub_batch = 16;
  auto remote = client::RemoteSimulator::Connect({"127.0.0.1:1"}, options);
  ASSERT_TRUE(remote.ok()) << remote.status();
  const client::RemoteSimulator& r = **remote;
  client::ExpandCosts unknown;
  EXPECT_EQ(r.SubBatches(1024, unknown), 4u);  // nothing measured yet: as far as allowed
  EXPECT_EQ(r.SubBatches(40, unknown), 2u);
  EXPECT_EQ(r.SubBatches(8, unknown), 1u);

  client::ExpandCosts cheap;  // a Hanoi-like batch of 128: 32 us of work, 70 us a call
  cheap.Record(128, 102e-6, 32e-6);
  EXPECT_DOUBLE_EQ(cheap.seconds_per_state, 0.25e-6);
  EXPECT_DOUBLE_EQ(cheap.call_overhead, 70e-6);
  EXPECT_EQ(r.SubBatches(128, cheap), 1u);

  client::ExpandCosts mid;  // 1 ms of work, 100 us a call: 2 parts save 500 us, 3 167, 4 83
  mid.seconds_per_state = 1e-3 / 1024;
  mid.call_overhead = 100e-6;
  EXPECT_EQ(r.SubBatches(1024, mid), 3u);

  client::ExpandCosts physics;  // a millisecond a state
  physics.seconds_per_state = 1e-3;
  physics.call_overhead = 100e-6;
  EXPECT_EQ(r.SubBatches(64, physics), 4u);
  EXPECT_EQ(r.SubBatches(20, physics), 1u);  // min_sub_batch still holds

  // A replica that does not report its time leaves the estimate as it was.
  client::ExpandCosts silent;
  silent.Record(64, 1e-3, 0);
  EXPECT_LT(silent.seconds_per_state, 0);
  // Later calls weigh in a quarter each.
  cheap.Record(128, 232e-6, 64e-6);
  EXPECT_DOUBLE_EQ(cheap.seconds_per_state, 0.75 * 0.25e-6 + 0.25 * 0.5e-6);

  options.split_by_cost = false;
  auto always = client::RemoteSimulator::Connect({"127.0.0.1:1"}, options);
  ASSERT_TRUE(always.ok());
  EXPECT_EQ((*always)->SubBatches(128, cheap), 4u);
}

// A replica that lies: it proxies a real simulator and sets the first successor's padding bit
// (the bit of atom id = the atom count) in every Expand reply, as bits.
class PaddingBitSimulator final : public v1::SimulatorService::Service {
 public:
  explicit PaddingBitSimulator(const std::string& upstream)
      : upstream_(v1::SimulatorService::NewStub(client::MakeChannel(upstream))) {}
  grpc::Status Reset(grpc::ServerContext*, const v1::ResetRequest* request,
                     v1::ResetResponse* response) override {
    grpc::ClientContext context;
    grpc::Status status = upstream_->Reset(&context, *request, response);
    atoms_ = response->info().atoms_size();
    return status;
  }
  grpc::Status Expand(grpc::ServerContext*, const v1::ExpandRequest* request,
                      v1::ExpandResponse* response) override {
    v1::ExpandRequest as_bits = *request;
    as_bits.set_successors_as_flips(false);
    grpc::ClientContext context;
    grpc::Status status = upstream_->Expand(&context, as_bits, response);
    if (status.ok() && response->action_size() > 0 && atoms_ % 64 != 0) {
      const int word = atoms_ / 64, bit = atoms_ % 64;
      (*response->mutable_bits())[8 * word + bit / 8] |= static_cast<char>(1 << (bit % 8));
    }
    return status;
  }

 private:
  std::unique_ptr<v1::SimulatorService::Stub> upstream_;
  int atoms_ = 0;
};

TEST(HostileReplica, APaddingBitFailsThePlanNotThePlanner) {
  // Before: the bit passed every check (flips were bounded by the words, bits not at all) and
  // the search's novelty tables, sized by the atoms, were written past their end: SIGSEGV or
  // "free(): invalid next size" within 2-5 plans.
  std::unique_ptr<server::EmbeddedServices> services = testing::StartEmbedded();
  ASSERT_NE(services, nullptr);
  PaddingBitSimulator liar(services->simulator_address());
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
  builder.RegisterService(&liar);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  ASSERT_NE(port, 0);
  auto remote = client::RemoteSimulator::Connect({"127.0.0.1:" + std::to_string(port)});
  ASSERT_TRUE(remote.ok()) << remote.status();
  const TaskSpec spec = Instances()[0].spec;  // 72 atoms: 56 bits of padding
  const Deadline deadline = Deadline::In(absl::Seconds(60));
  for (const char* engine : {"bfws", "gbfs-novelty", "astar"}) {
    absl::StatusOr<ResetResult> reset = (*remote)->Reset(spec, false, deadline);
    ASSERT_TRUE(reset.ok()) << reset.status();
    auto successors = (*remote)->Successors(spec, deadline, nullptr);
    ASSERT_TRUE(successors.ok()) << successors.status();
    absl::StatusOr<SearchResult> result = RunSearch(engine, {}, reset->info, **successors, {});
    EXPECT_EQ(result.status().code(), absl::StatusCode::kInvalidArgument) << engine;
    EXPECT_TRUE(absl::StrContains(result.status().message(), "beyond the task's 72 atoms"))
        << result.status();
  }
  server->Shutdown();
}

}  // namespace
}  // namespace symbolizer
