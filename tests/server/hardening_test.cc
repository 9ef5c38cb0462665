// Hardening of the services (issue 14), on real loopback servers: Expand
// amplification bounded by limits decided before the work (states, successors,
// reply bytes; padding bits rejected), an RPC log and metrics that record the
// status the client received, clear INVALID_ARGUMENT for a request gRPC cannot
// parse, a bound on metric labels for invented method names, the grounding RPCs
// validating vocabularies and objects like the PDDL parser, and a shutdown that
// cancels calls its grace did not let finish (clients see CANCELLED).
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "core/grounding/oracle_grounder.h"
#include "gmock/gmock.h"
#include "grpcpp/generic/generic_stub.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "proto/convert/convert.h"
#include "server/common/metrics.h"
#include "server/common/server_runner.h"
#include "server/grounding/grounding_service.h"
#include "server/simulator/simulator_service.h"
#include "sim/pddl/pddl_world.h"
#include "sim/simulator.h"
#include "symbolizer/v1/grounding.grpc.pb.h"
#include "symbolizer/v1/simulator.grpc.pb.h"
#include "tests/server/hardening_tasks.h"

namespace symbolizer {
namespace {

using testing::ChainTask;
using ::testing::HasSubstr;
using testing::StackTask;

class HardeningTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sim::RegisterBuiltinWorlds(registry_);
    simulator_ = std::make_unique<sim::Simulator>(registry_);
    server::SimulatorLimits limits;
    limits.max_expand_successors = 1000;
    sim_service_ =
        std::make_unique<server::SimulatorServiceImpl>(*simulator_, *metrics_, 8, limits);
    server::ServerOptions options;
    options.metrics = metrics_;
    options.shutdown_grace = absl::Seconds(2);
    options.rpc_log = [this](absl::string_view line) {
      absl::MutexLock lock(&mu_);
      log_.emplace_back(line);
    };
    runner_ = std::make_unique<server::ServerRunner>(options);
    runner_->AddService(sim_service_.get(), server::kSimulatorServiceName);
    runner_->AddService(&grounding_service_, "symbolizer.v1.GroundingService");
    ASSERT_TRUE(runner_->Start().ok());
    channel_ = grpc::CreateChannel(runner_->address(), grpc::InsecureChannelCredentials());
    sim_ = v1::SimulatorService::NewStub(channel_);
  }

  // The server first: a call may close (and be logged) during its shutdown, and the log sink
  // writes into this fixture.
  void TearDown() override { runner_.reset(); }

  // The log line of the last RPC to `method`.
  std::string LastLogLine(absl::string_view method) {
    absl::MutexLock lock(&mu_);
    for (auto it = log_.rbegin(); it != log_.rend(); ++it) {
      if (absl::StrContains(*it, absl::StrCat("\"method\":\"", method, "\""))) return *it;
    }
    return "";
  }

  // Whether a log line of `method` holding `text` appears within 5 s (a request gRPC could not
  // parse is logged once its call has closed, just after the client has the status).
  bool LogsWithin5s(absl::string_view method, absl::string_view text) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (std::chrono::steady_clock::now() < give_up) {
      if (absl::StrContains(LastLogLine(method), text)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }

  v1::ExpandRequest ExpandAllBitsSet(const TaskSpec& spec, int states, bool padding) {
    v1::ResetRequest reset;
    convert::ToProto(spec, reset.mutable_spec());
    v1::ResetResponse info;
    grpc::ClientContext context;
    EXPECT_TRUE(sim_->Reset(&context, reset, &info).ok());
    const size_t atoms = static_cast<size_t>(info.info().atoms_size());
    State all(atoms);
    for (AtomId a = 0; a < atoms; ++a) all.Set(a);
    if (padding) all.bits.back() = ~uint64_t{0};
    v1::ExpandRequest request;
    convert::ToProto(spec, request.mutable_spec());
    request.set_num_states(static_cast<uint32_t>(states));
    for (int i = 0; i < states; ++i) convert::AppendBits(all.bits, request.mutable_bits());
    return request;
  }

  grpc::Status Raw(const std::string& method, const std::string& bytes, grpc::ByteBuffer* reply) {
    grpc::GenericStub stub(channel_);
    grpc::Slice slice(bytes);
    grpc::ByteBuffer request(&slice, 1);
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    grpc::Status status;
    bool done = false;
    absl::Mutex mu;
    stub.UnaryCall(&context, method, grpc::StubOptions(), &request, reply, [&](grpc::Status s) {
      absl::MutexLock lock(&mu);
      status = std::move(s);
      done = true;
    });
    absl::MutexLock lock(&mu);
    mu.Await(absl::Condition(&done));
    return status;
  }

  sim::WorldRegistry registry_;
  std::unique_ptr<sim::Simulator> simulator_;
  std::shared_ptr<server::Metrics> metrics_ = std::make_shared<server::Metrics>();
  std::unique_ptr<server::SimulatorServiceImpl> sim_service_;
  OracleGrounder oracle_;
  server::GroundingServiceImpl grounding_service_{oracle_, *metrics_,
                                                  server::DescribedAs({"oracle", "", "", "", {}})};
  std::unique_ptr<server::ServerRunner> runner_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::SimulatorService::Stub> sim_;
  absl::Mutex mu_;
  std::vector<std::string> log_ ABSL_GUARDED_BY(mu_);
};

TEST_F(HardeningTest, ExpandBeyondTheSuccessorLimitFailsEarlyAndTheLogSaysSo) {
  // Before: 20,000 all-true states of a 306-atom task cost 18.6 s and 1.27 GB,
  // then a reply the client refused while the server logged OK.
  v1::ExpandRequest request = ExpandAllBitsSet(StackTask(12), 2000, false);  // 144 per state
  v1::ExpandResponse response;
  grpc::ClientContext context;
  const grpc::Status status = sim_->Expand(&context, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(status.error_message(),
              HasSubstr("exceeds the limit of 1000 (--max_expand_successors)"));
  // Checked before each state's successors are built: the 7th state's would pass 1000.
  EXPECT_THAT(status.error_message(), HasSubstr("after 6 of 2000 states"));
  EXPECT_THAT(LastLogLine("Expand"), HasSubstr("\"code\":\"RESOURCE_EXHAUSTED\""));

  v1::ExpandRequest small = ExpandAllBitsSet(StackTask(12), 5, false);
  grpc::ClientContext ok_context;
  ASSERT_TRUE(sim_->Expand(&ok_context, small, &response).ok());
  EXPECT_EQ(response.action_size(), 5 * 144);
}

TEST_F(HardeningTest, PaddingBitsBeyondTheLastAtomAreRejected) {
  v1::ExpandRequest request = ExpandAllBitsSet(StackTask(3), 1, true);
  v1::ExpandResponse response;
  grpc::ClientContext context;
  const grpc::Status status = sim_->Expand(&context, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("sets bits beyond the task's"));
}

TEST_F(HardeningTest, UnparseableRequestGetsInvalidArgumentWithAMessage) {
  // Before: INTERNAL (UNIMPLEMENTED from the planner) with an empty message.
  grpc::ByteBuffer reply;
  const grpc::Status status = Raw("/symbolizer.v1.SimulatorService/Reset",
                                  std::string("\x0a\xff\xff\xff\xff\x0f", 6), &reply);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(),
              HasSubstr("not a valid /symbolizer.v1.SimulatorService/Reset message"));
  EXPECT_TRUE(LogsWithin5s("Reset", "\"code\":\"INVALID_ARGUMENT\"")) << LastLogLine("Reset");

  // A spec whose PDDL is not UTF-8, as a careless client would serialise it.
  v1::ResetRequest reset;
  reset.mutable_spec()->set_world("pddl");
  reset.mutable_spec()->set_domain_pddl("(define (domain caf\xe9))");
  const grpc::Status utf8 =
      Raw("/symbolizer.v1.SimulatorService/Reset", reset.SerializeAsString(), &reply);
  EXPECT_EQ(utf8.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(utf8.error_message(), HasSubstr("not UTF-8"));
}

TEST_F(HardeningTest, InventedMethodNamesShareOneMetricLabel) {
  // Before: every unknown method became a label; 20,000 names made /metrics 40
  // MB.
  grpc::ByteBuffer reply;
  for (int i = 0; i < 200; ++i) {
    const grpc::Status s = Raw(absl::StrCat("/evil.Service", i, "/Method", i), "", &reply);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::UNIMPLEMENTED);
  }
  size_t series = 0;
  bool unknown = false;
  for (const prometheus::MetricFamily& family : metrics_->registry()->Collect()) {
    if (family.name != "grpc_server_call_duration_seconds") continue;
    for (const prometheus::ClientMetric& metric : family.metric) {
      ++series;
      for (const prometheus::ClientMetric::Label& label : metric.label) {
        EXPECT_THAT(label.value, ::testing::Not(HasSubstr("evil")));
        unknown |= label.name == "grpc_method" && label.value == "other";
      }
    }
  }
  EXPECT_TRUE(unknown);
  EXPECT_LT(series, 50u);
  EXPECT_EQ(server::MethodLabels("/symbolizer.v1.SimulatorService/Expand").second, "Expand");
  EXPECT_EQ(server::MethodLabels("/grpc.health.v1.Health/Check").first, "grpc.health.v1.Health");
}

TEST_F(HardeningTest, GroundingRpcsRejectWhatTheParserRejects) {
  auto grounding = v1::GroundingService::NewStub(channel_);
  v1::GroundGoalRequest request;
  v1::Vocabulary* vocabulary = request.mutable_vocabulary();
  v1::TypeDef* a = vocabulary->add_types();
  a->set_name("a");
  a->add_parents("b");
  v1::TypeDef* b = vocabulary->add_types();
  b->set_name("b");
  b->add_parents("a");
  request.set_goal_text("anything");
  v1::GroundGoalResponse response;
  grpc::ClientContext context;
  grpc::Status status = grounding->GroundGoal(&context, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("cyclic type hierarchy"));

  vocabulary->clear_types();
  vocabulary->add_types()->set_name("block");
  v1::Object* x = request.add_objects();
  x->set_name("x");
  x->set_type("plate");
  grpc::ClientContext unknown_type;
  status = grounding->GroundGoal(&unknown_type, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("object 'x' has an unknown type 'plate'"));

  x->set_type("block");
  *request.add_objects() = *x;
  grpc::ClientContext duplicate;
  status = grounding->GroundGoal(&duplicate, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("duplicate object 'x'"));
}

TEST_F(HardeningTest, ACallToAServiceServedElsewhereSaysWhatIsServedHere) {
  // Before: a planner's call to this address got INVALID_ARGUMENT "malformed protobuf" (or an
  // empty message), not a word about having dialled a simulator.
  grpc::ByteBuffer reply;
  const grpc::Status status =
      Raw("/symbolizer.v1.PlannerService/ListEngines", std::string(), &reply);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNIMPLEMENTED);
  EXPECT_THAT(status.error_message(),
              HasSubstr("this server serves symbolizer.v1.SimulatorService, "
                        "symbolizer.v1.GroundingService; not symbolizer.v1.PlannerService"));
  // A method a served service lacks stays gRPC's plain UNIMPLEMENTED.
  EXPECT_EQ(Raw("/symbolizer.v1.SimulatorService/NoSuchMethod", std::string(), &reply).error_code(),
            grpc::StatusCode::UNIMPLEMENTED);
}

TEST_F(HardeningTest, ClientsThatGiveUpMidRequestAreLoggedAsTheyEnded) {
  // Before: a client whose deadline passed while its request was still arriving was logged
  // INVALID_ARGUMENT ("not a valid ... message"): gRPC ends such a call with the status it gives
  // an unparsable request. Large requests with deadlines of a few milliseconds end mid-transfer.
  v1::ResetRequest reset;
  convert::ToProto(StackTask(3), reset.mutable_spec());
  reset.mutable_spec()->set_options_json(std::string(32 << 20, ' '));
  int gave_up = 0;
  for (int ms = 1; ms <= 12; ++ms) {
    v1::ResetResponse response;
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(ms));
    const grpc::Status status = sim_->Reset(&context, reset, &response);
    gave_up += status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED;
  }
  EXPECT_GT(gave_up, 0);
  // Every call that reached the server has closed within a second.
  std::this_thread::sleep_for(std::chrono::seconds(1));
  absl::MutexLock lock(&mu_);
  for (const std::string& line : log_) {
    if (absl::StrContains(line, "\"method\":\"Reset\"")) {
      EXPECT_THAT(line, ::testing::Not(HasSubstr("INVALID_ARGUMENT")));
    }
  }
}

TEST_F(HardeningTest, ShutdownMidCompilationEndsWithinTheGraceAndClientsSeeCancelled) {
  // Before: SIGTERM with a 5 s grace left a compiling process alive for over 48
  // s, and its clients saw UNAVAILABLE.
  grpc::Status status;
  std::thread call([&] {
    v1::ResetRequest reset;
    convert::ToProto(ChainTask(20'000), reset.mutable_spec());
    v1::ResetResponse response;
    grpc::ClientContext context;
    status = sim_->Reset(&context, reset, &response);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto start = std::chrono::steady_clock::now();
  runner_->Shutdown();
  runner_->Wait();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  call.join();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED)
      << status.error_message() << " " << LastLogLine("Reset");
  EXPECT_LT(seconds, 2.5);  // the grace is 2 s
  EXPECT_THAT(LastLogLine("Reset"), HasSubstr("\"code\":\"CANCELLED\""));
}

TEST_F(HardeningTest, CompilationStopsAtTheDeadlineAndAtTheCompileTimeLimit) {
  // Before: a Plan whose client gave up at 3 s kept both replicas compiling for
  // 266 s.
  v1::ResetRequest reset;
  convert::ToProto(ChainTask(20'000), reset.mutable_spec());
  v1::ResetResponse response;
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(500));
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(sim_->Reset(&context, reset, &response).error_code(),
            grpc::StatusCode::DEADLINE_EXCEEDED);
  // The server's handler is free again soon after: the log line is written when
  // it returns.
  while (LastLogLine("Reset").empty() &&
         std::chrono::steady_clock::now() - start < std::chrono::seconds(10)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
  EXPECT_THAT(LastLogLine("Reset"), HasSubstr("\"code\":\"DEADLINE_EXCEEDED\""));

  sim::Simulator limited(registry_, 1, TaskLimits{}, absl::Milliseconds(300));
  absl::StatusOr<std::shared_ptr<const sim::WorldTask>> task = limited.Task(ChainTask(20'000));
  EXPECT_EQ(task.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(task.status().message()), HasSubstr("--max_compile_seconds"));
}

TEST(SimulatorQueueTest, CallsBeyondTheWorkersAndTheQueueAreResourceExhausted) {
  sim::WorldRegistry registry;
  sim::RegisterBuiltinWorlds(registry);
  sim::Simulator simulator(registry);
  server::Metrics metrics;
  server::SimulatorLimits limits;
  limits.workers = 1;
  limits.max_queued_calls = 1;
  server::SimulatorServiceImpl service(simulator, metrics, 8, limits);
  server::ServerRunner runner(server::ServerOptions{});
  runner.AddService(&service, server::kSimulatorServiceName);
  ASSERT_TRUE(runner.Start().ok());
  auto sim = v1::SimulatorService::NewStub(
      grpc::CreateChannel(runner.address(), grpc::InsecureChannelCredentials()));

  // Two compilations that take far longer than the test: one runs, one waits.
  v1::ResetRequest slow;
  convert::ToProto(ChainTask(20'000), slow.mutable_spec());
  grpc::ClientContext contexts[2];
  grpc::Status statuses[2];
  std::vector<std::thread> calls;
  for (int i = 0; i < 2; ++i) {
    calls.emplace_back([&, i] {
      v1::ResetResponse response;
      statuses[i] = sim->Reset(&contexts[i], slow, &response);
    });
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  v1::ResetRequest quick;
  convert::ToProto(StackTask(2), quick.mutable_spec());
  v1::ResetResponse response;
  grpc::ClientContext context;
  const grpc::Status busy = sim->Reset(&context, quick, &response);
  EXPECT_EQ(busy.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << busy.error_message();
  EXPECT_THAT(busy.error_message(), HasSubstr("--max_queued_calls"));

  // Cancelled, the compilation stops and the waiting call ends at once: the worker is soon free.
  for (grpc::ClientContext& c : contexts) c.TryCancel();
  for (std::thread& t : calls) t.join();
  for (const grpc::Status& s : statuses) EXPECT_EQ(s.error_code(), grpc::StatusCode::CANCELLED);
  grpc::Status again;
  const auto start = std::chrono::steady_clock::now();
  for (;; std::this_thread::sleep_for(std::chrono::milliseconds(10))) {
    grpc::ClientContext c;
    again = sim->Reset(&c, quick, &response);
    if (again.error_code() != grpc::StatusCode::RESOURCE_EXHAUSTED ||
        std::chrono::steady_clock::now() - start > std::chrono::seconds(5)) {
      break;
    }
  }
  EXPECT_TRUE(again.ok()) << again.error_message();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
  runner.Shutdown();
  runner.Wait();
}

}  // namespace
}  // namespace symbolizer
