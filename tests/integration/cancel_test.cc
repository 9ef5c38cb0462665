// Deadlines and cancellation of Plan over real gRPC: a planner service on a loopback port (in
// this process, so the test can see when its search ends) over a RemoteSimulator to two real
// symbolizer-sim processes. The port the planner uses is wrapped to record the deadlines the
// child calls get (deadline, request id) and the moment the search's successor generator is
// released (the search has returned). Cancelling a Plan, or closing a PlanStream, must end the
// search within 100 ms; a Plan's deadline must reach every child call, and the search must end
// before it passes, so the answer (TIME_LIMIT and the search's figures) still arrives.
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "absl/synchronization/mutex.h"
#include "absl/synchronization/notification.h"
#include "client/channel.h"
#include "client/remote_simulator.h"
#include "core/grounding/oracle_grounder.h"
#include "core/util/status_macros.h"
#include "gtest/gtest.h"
#include "server/common/server_runner.h"
#include "server/planner/planner_service.h"
#include "symbolizer/v1/planner.grpc.pb.h"
#include "tests/integration/server_process.h"
#include "tests/testing/test_files.h"

namespace symbolizer {
namespace {

using Clock = std::chrono::steady_clock;

const std::string kData = std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/";
const std::string kBin = std::string(SYMBOLIZER_BINARY_DIR) + "/server/";
constexpr auto kStopWithin = std::chrono::milliseconds(100);

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// Forwards to a real port and records what the planner asked of it.
class ObservedSimulator : public SimulatorPort {
 public:
  explicit ObservedSimulator(SimulatorPort& inner) : inner_(inner) {}

  absl::StatusOr<ResetResult> Reset(const TaskSpec& spec, bool render,
                                    const CallContext& call) override {
    Record(call);
    return inner_.Reset(spec, render, call);
  }
  absl::StatusOr<std::unique_ptr<SuccessorGenerator>> Successors(
      const TaskSpec& spec, const CallContext& call, const CancellationFlag* cancel) override {
    Record(call);
    SYM_ASSIGN_OR_RETURN(std::unique_ptr<SuccessorGenerator> inner,
                         inner_.Successors(spec, call, cancel));
    return std::unique_ptr<SuccessorGenerator>(
        std::make_unique<ObservedGenerator>(*this, std::move(inner)));
  }
  absl::StatusOr<std::optional<State>> Step(const TaskSpec& spec, const State& state,
                                            ActionId action, const CallContext& call) override {
    Record(call);
    return inner_.Step(spec, state, action, call);
  }
  absl::StatusOr<Observation> Render(const TaskSpec& spec, const State& state,
                                     const CallContext& call) override {
    Record(call);
    return inner_.Render(spec, state, call);
  }
  absl::StatusOr<std::string> BuiltinDomain(const std::string& world,
                                            const CallContext& call) override {
    Record(call);
    return inner_.BuiltinDomain(world, call);
  }

  // Waits until the search has expanded `n` batches.
  bool WaitSearching(int n) {
    absl::MutexLock lock(&mu_);
    auto reached = [this, n]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) { return expand_calls_ >= n; };
    return mu_.AwaitWithTimeout(absl::Condition(&reached), absl::Seconds(60));
  }
  // When the search released its generator, or nullopt after 10 s.
  std::optional<Clock::time_point> WaitSearchEnded() {
    if (!ended_.WaitForNotificationWithTimeout(absl::Seconds(10))) return std::nullopt;
    return ended_at_;
  }
  std::vector<CallContext> calls() {
    absl::MutexLock lock(&mu_);
    return calls_;
  }

 private:
  class ObservedGenerator : public SuccessorGenerator {
   public:
    ObservedGenerator(ObservedSimulator& owner, std::unique_ptr<SuccessorGenerator> inner)
        : owner_(owner), inner_(std::move(inner)) {}
    ~ObservedGenerator() override {
      inner_.reset();
      owner_.ended_at_ = Clock::now();
      owner_.ended_.Notify();
    }
    absl::Status Expand(absl::Span<const StateView> states, ExpandResult& out) override {
      absl::Status status = inner_->Expand(states, out);
      absl::MutexLock lock(&owner_.mu_);
      ++owner_.expand_calls_;
      return status;
    }
    size_t preferred_batch() const override { return inner_->preferred_batch(); }

   private:
    ObservedSimulator& owner_;
    std::unique_ptr<SuccessorGenerator> inner_;
  };

  void Record(const CallContext& call) {
    absl::MutexLock lock(&mu_);
    calls_.push_back(call);
  }

  SimulatorPort& inner_;
  absl::Mutex mu_;
  int expand_calls_ ABSL_GUARDED_BY(mu_) = 0;
  std::vector<CallContext> calls_ ABSL_GUARDED_BY(mu_);
  absl::Notification ended_;
  Clock::time_point ended_at_;
};

class CancelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(sim_a_.Start(kBin + "symbolizer-sim", {})) << sim_a_.log();
    ASSERT_TRUE(sim_b_.Start(kBin + "symbolizer-sim", {})) << sim_b_.log();
    auto remote = client::RemoteSimulator::Connect({sim_a_.address(), sim_b_.address()});
    ASSERT_TRUE(remote.ok()) << remote.status();
    remote_ = std::move(*remote);
    observed_ = std::make_unique<ObservedSimulator>(*remote_);
    server::ServerOptions options;
    options.listen = "127.0.0.1:0";
    runner_ = std::make_unique<server::ServerRunner>(options);
    service_ =
        std::make_unique<server::PlannerServiceImpl>(*observed_, grounder_, runner_->metrics());
    runner_->AddService(service_.get(), server::kPlannerServiceName);
    ASSERT_TRUE(runner_->Start().ok());
    stub_ = v1::PlannerService::NewStub(client::MakeChannel(runner_->address()));
  }
  void TearDown() override {
    if (runner_) runner_->Shutdown();
  }

  // A search that would run for hours: breadth-first over a 306-atom blocks_medium problem.
  static v1::PlanRequest EndlessRequest() {
    v1::PlanRequest request;
    request.set_world("pddl");
    request.set_domain_pddl(ReadTestFile(kData + "blocks_medium.pddl"));
    request.set_problem_pddl(ReadTestFile(kData + "blocks_medium/problem10.pddl"));
    request.mutable_ground_observation()->set_value(false);
    request.set_engine("bfs");
    return request;
  }

  testing::ServerProcess sim_a_, sim_b_;
  std::unique_ptr<client::RemoteSimulator> remote_;
  std::unique_ptr<ObservedSimulator> observed_;
  OracleGrounder grounder_;
  std::unique_ptr<server::PlannerServiceImpl> service_;
  std::unique_ptr<server::ServerRunner> runner_;
  std::unique_ptr<v1::PlannerService::Stub> stub_;
};

TEST_F(CancelTest, CancelledPlanStopsTheSearchWithin100ms) {
  grpc::ClientContext context;
  const v1::PlanRequest request = EndlessRequest();
  v1::PlanResponse response;
  grpc::Status status;
  std::thread call([&] { status = stub_->Plan(&context, request, &response); });
  ASSERT_TRUE(observed_->WaitSearching(20));
  const Clock::time_point cancelled_at = Clock::now();
  context.TryCancel();
  std::optional<Clock::time_point> ended = observed_->WaitSearchEnded();
  call.join();
  ASSERT_TRUE(ended.has_value()) << "the search did not stop within 10 s of the cancel";
  std::printf("search stopped %.1f ms after the cancel\n", Ms(*ended - cancelled_at));
  EXPECT_LT(*ended - cancelled_at, kStopWithin) << Ms(*ended - cancelled_at) << " ms";
  EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED);
}

TEST_F(CancelTest, ClosedPlanStreamStopsTheSearchWithin100ms) {
  grpc::ClientContext context;
  std::unique_ptr<grpc::ClientReader<v1::PlanStreamResponse>> reader =
      stub_->PlanStream(&context, EndlessRequest());
  v1::PlanStreamResponse event;
  ASSERT_TRUE(reader->Read(&event));  // a progress event: the search is running
  ASSERT_TRUE(event.has_progress());
  ASSERT_TRUE(observed_->WaitSearching(20));
  const Clock::time_point closed_at = Clock::now();
  context.TryCancel();
  std::optional<Clock::time_point> ended = observed_->WaitSearchEnded();
  ASSERT_TRUE(ended.has_value()) << "the search did not stop within 10 s of closing the stream";
  std::printf("search stopped %.1f ms after the stream was closed\n", Ms(*ended - closed_at));
  EXPECT_LT(*ended - closed_at, kStopWithin) << Ms(*ended - closed_at) << " ms";
  while (reader->Read(&event)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
}

TEST_F(CancelTest, DeadlineAndRequestIdReachEveryChildCallAndTheSearchEndsBeforeTheDeadline) {
  constexpr auto kBudget = std::chrono::milliseconds(1500);
  grpc::ClientContext context;
  context.AddMetadata("x-request-id", "cancel-test-7");
  const Clock::time_point expires = Clock::now() + kBudget;
  context.set_deadline(std::chrono::system_clock::now() + kBudget);
  v1::PlanResponse response;
  grpc::Status status = stub_->Plan(&context, EndlessRequest(), &response);
  // The search ends early enough (a tenth of the time left) for the answer to arrive: the
  // outcome and the search's figures, not a bare DEADLINE_EXCEEDED.
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.outcome(), v1::OUTCOME_TIME_LIMIT);
  EXPECT_GT(response.stats().expanded(), 0);
  std::optional<Clock::time_point> ended = observed_->WaitSearchEnded();
  ASSERT_TRUE(ended.has_value()) << "the search outlived its deadline by 10 s";
  std::printf("search stopped %.1f ms before the deadline\n", Ms(expires - *ended));
  EXPECT_LT(*ended, expires) << Ms(*ended - expires) << " ms after the deadline";

  // Reset (compiling the problem) and the search's generator both got the call's deadline (the
  // same instant up to clock conversions, not an infinite or a fresh one) and its request id.
  const std::vector<CallContext> calls = observed_->calls();
  ASSERT_GE(calls.size(), 2u);
  for (const CallContext& call : calls) {
    EXPECT_EQ(call.request_id, "cancel-test-7");
    ASSERT_FALSE(call.deadline.infinite());
    EXPECT_LT(std::chrono::abs(call.deadline.time_point() - expires), std::chrono::milliseconds(50))
        << Ms(call.deadline.time_point() - expires) << " ms off the call's deadline";
  }
}

}  // namespace
}  // namespace symbolizer
