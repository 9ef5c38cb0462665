// Hardening (issue 14) through the binaries where the cases were found: the
// `symbolizer` CLI on a device, a non-UTF-8 file, an empty file and a BOM/CR
// file; `symbolizer-sim` with its limit flags, ending within its grace on
// SIGTERM mid-compilation with clients seeing CANCELLED; and fail-over past a
// stalled replica with the default attempt timeout.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "client/channel.h"
#include "client/remote_simulator.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "proto/convert/convert.h"
#include "symbolizer/v1/simulator.grpc.pb.h"
#include "tests/integration/server_process.h"
#include "tests/server/hardening_tasks.h"
#include "tests/testing/in_process_simulator.h"
#include "tests/testing/metrics.h"
#include "tests/testing/test_files.h"

namespace symbolizer {
namespace {

using ::testing::HasSubstr;

const std::string kBin = std::string(SYMBOLIZER_BINARY_DIR);
const std::string kData = std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/";

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string WriteTemp(const std::string& name, const std::string& bytes) {
  const std::string path = ::testing::TempDir() + "/hardening_" + std::to_string(getpid()) + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// Exit code and stderr of `symbolizer plan --domain blocks.pddl --problem
// PROBLEM`.
std::pair<int, std::string> PlanWithProblem(const std::string& problem) {
  const std::string err = WriteTemp("stderr.txt", "");
  const std::string command =
      absl::StrCat(kBin, "/client/symbolizer plan --quiet --domain ", kData,
                   "blocks.pddl --problem ", problem, " >/dev/null 2>", err);
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadTestFile(err)};
}

TEST(HardeningCliTest, ADeadlineEndsTheSearchWithItsOutcomeAndStatistics) {
  // Before: `--deadline 2` on a search that needs longer printed only "PlanStream: Deadline
  // Exceeded" (exit 2), where `--time_limit 2` answers TIME_LIMIT with the search's figures.
  const std::string out = WriteTemp("deadline.json", "");
  const std::string command = absl::StrCat(
      kBin, "/client/symbolizer plan --quiet --engine symbolizer --deadline 2 --format json",
      " --domain ", kData, "blocks_medium.pddl --problem ", kData, "blocks_medium/problem10.pddl >",
      out, " 2>/dev/null");
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(command.c_str());
  EXPECT_LT(SecondsSince(start), 4.0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);  // an outcome other than SOLVED, not an error (2)
  const std::string json = ReadTestFile(out);
  EXPECT_THAT(json, HasSubstr("\"outcome\": \"TIME_LIMIT\"")) << json.substr(0, 400);
  EXPECT_THAT(json, ::testing::ContainsRegex("\"expanded\": [1-9]"));
}

TEST(HardeningCliTest, BadFilesGiveClearErrorsAndOddLineEndingsPlan) {
  // Before: /dev/zero grew until std::bad_alloc aborted the CLI (signal 6).
  auto [code, err] = PlanWithProblem("/dev/zero");
  EXPECT_EQ(code, 2) << err;
  EXPECT_THAT(err, HasSubstr("problem file '/dev/zero' is larger than the limit of"));
  // Before: "symbolizer plan:  [UNIMPLEMENTED]" with no message.
  std::tie(code, err) = PlanWithProblem(WriteTemp("latin1.pddl", "(define (problem caf\xe9))"));
  EXPECT_EQ(code, 2);
  EXPECT_THAT(err, HasSubstr("is not valid UTF-8 (line 1, byte 0xe9"));
  // Before: the empty file's error did not name it.
  const std::string empty = WriteTemp("empty.pddl", "");
  std::tie(code, err) = PlanWithProblem(empty);
  EXPECT_EQ(code, 2);
  EXPECT_THAT(err, HasSubstr("problem file '" + empty + "' is empty"));
  // A UTF-8 byte order mark and old-Mac CR line endings plan like the original.
  std::string problem = ReadTestFile(kData + "blocks/problem1.pddl");
  for (char& c : problem) c = c == '\n' ? '\r' : c;
  std::tie(code, err) = PlanWithProblem(WriteTemp("cr.pddl", "\xEF\xBB\xBF" + problem));
  EXPECT_EQ(code, 0) << err;
}

class HardeningSimTest : public ::testing::Test {
 protected:
  std::unique_ptr<v1::SimulatorService::Stub> Stub(const testing::ServerProcess& sim) {
    return v1::SimulatorService::NewStub(client::MakeChannel(sim.address()));
  }
};

TEST_F(HardeningSimTest, LimitFlagsBoundExpand) {
  testing::ServerProcess sim;
  ASSERT_TRUE(sim.Start(kBin + "/server/symbolizer-sim", {"--max_expand_states", "10"}))
      << sim.log();
  v1::ExpandRequest request;
  convert::ToProto(testing::StackTask(3), request.mutable_spec());
  request.set_num_states(11);
  request.set_bits(std::string(11 * 8, '\0'));
  v1::ExpandResponse response;
  grpc::ClientContext context;
  const grpc::Status status = Stub(sim)->Expand(&context, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(status.error_message(),
              HasSubstr("batch of 11 states exceeds the limit of 10 (--max_expand_states)"));
}

TEST_F(HardeningSimTest, ATakenPortIsAnErrorAtStartup) {
  // Before: a second symbolizer-sim on a port the first held printed "listening" and kept
  // running (gRPC's SO_REUSEPORT), and the kernel split the first one's connections with it.
  testing::ServerProcess first, second;
  ASSERT_TRUE(first.Start(kBin + "/server/symbolizer-sim", {})) << first.log();
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(second.Start(kBin + "/server/symbolizer-sim", {"--listen", first.address()}));
  EXPECT_LT(SecondsSince(start), 5.0);
  EXPECT_THAT(second.log(),
              HasSubstr("cannot listen on " + first.address() + ": address already in use"));
  EXPECT_EQ(second.Terminate(), 2);
  // Asked for, the port is shared.
  testing::ServerProcess shared, sharing;
  ASSERT_TRUE(shared.Start(kBin + "/server/symbolizer-sim", {"--share_port"})) << shared.log();
  EXPECT_TRUE(sharing.Start(kBin + "/server/symbolizer-sim",
                            {"--share_port", "--listen", shared.address()}))
      << sharing.log();
}

TEST_F(HardeningSimTest, PlaintextBeyondLoopbackIsAWarning) {
  testing::ServerProcess open, local;
  ASSERT_TRUE(open.Start(kBin + "/server/symbolizer-sim", {"--listen", "0.0.0.0:0"})) << open.log();
  EXPECT_THAT(open.log(), HasSubstr("warning: serving 0.0.0.0:0 in plaintext without a token"));
  ASSERT_TRUE(local.Start(kBin + "/server/symbolizer-sim", {})) << local.log();
  EXPECT_THAT(local.log(), ::testing::Not(HasSubstr("warning")));
}

TEST_F(HardeningSimTest, SigtermMidCompilationEndsWithinTheGraceAndClientsSeeCancelled) {
  // Before: with a 5 s grace the process stayed alive for over 48 s; clients
  // saw UNAVAILABLE.
  testing::ServerProcess sim;
  ASSERT_TRUE(sim.Start(kBin + "/server/symbolizer-sim", {"--shutdown_grace_seconds", "2"}))
      << sim.log();
  grpc::Status status;
  std::thread call([&, stub = Stub(sim)] {
    v1::ResetRequest reset;
    convert::ToProto(testing::ChainTask(20'000), reset.mutable_spec());
    v1::ResetResponse response;
    grpc::ClientContext context;
    status = stub->Reset(&context, reset, &response);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(sim.Terminate(), 0);
  const double seconds = SecondsSince(start);
  call.join();
  EXPECT_LT(seconds, 3.5);  // the grace is 2 s
  EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED) << status.error_message();
}

TEST_F(HardeningSimTest, AStalledReplicaCostsOneAttemptTimeoutNotThePlan) {
  // Before: the default --sim_attempt_timeout 0 let one stalled replica hold
  // every call until the plan's deadline.
  testing::ServerProcess stalled, healthy;
  ASSERT_TRUE(stalled.Start(kBin + "/server/symbolizer-sim", {})) << stalled.log();
  ASSERT_TRUE(healthy.Start(kBin + "/server/symbolizer-sim", {})) << healthy.log();
  client::RemoteSimulatorOptions options;  // the defaults
  EXPECT_EQ(options.attempt_timeout, absl::Seconds(5));
  auto remote = client::RemoteSimulator::Connect({stalled.address(), healthy.address()}, options);
  ASSERT_TRUE(remote.ok()) << remote.status();
  const TaskSpec spec = testing::StackTask(3);
  absl::StatusOr<ResetResult> reset =
      (*remote)->Reset(spec, false, Deadline::In(absl::Seconds(30)));
  ASSERT_TRUE(reset.ok()) << reset.status();
  ASSERT_TRUE(stalled.Pause());
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 2; ++i) {  // round robin: one of them starts on the stalled replica
    absl::StatusOr<std::optional<State>> next =
        (*remote)->Step(spec, reset->info.initial, 0, Deadline::In(absl::Seconds(30)));
    EXPECT_TRUE(next.ok()) << next.status();
  }
  EXPECT_LT(SecondsSince(start), 12.0);
  stalled.Resume();
}

TEST_F(HardeningSimTest, AStalledReplicaCostsOneAttemptOnceForEveryCallUntilItAnswers) {
  // Before: each Plan's Resets went round robin, so every plan reached the stalled replica and
  // waited there for its own deadline (the Reset attempt timeout is 65 s), and a replica whose
  // attempt the caller's deadline ended was never passed over: 3 of 3 plans with a 10 s
  // deadline ended DEADLINE_EXCEEDED.
  testing::ServerProcess stalled, healthy;
  ASSERT_TRUE(stalled.Start(kBin + "/server/symbolizer-sim", {})) << stalled.log();
  ASSERT_TRUE(healthy.Start(kBin + "/server/symbolizer-sim", {})) << healthy.log();
  auto remote = client::RemoteSimulator::Connect({stalled.address(), healthy.address()}, {});
  ASSERT_TRUE(remote.ok()) << remote.status();
  for (int i = 0; i < 2; ++i) {  // both connected, as in a fleet that has served
    ASSERT_TRUE(
        (*remote)->Reset(testing::StackTask(2), false, Deadline::In(absl::Seconds(30))).ok());
  }
  ASSERT_TRUE(stalled.Pause());
  // A long call (a Reset's compile) on the stalled replica: the channel's keepalive fails it
  // within seconds, and the call moves on to the healthy replica.
  auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 6; ++i) {  // round robin would send every other one to the stalled replica
    const TaskSpec spec = testing::StackTask(3 + i);
    absl::StatusOr<ResetResult> reset =
        (*remote)->Reset(spec, false, Deadline::In(absl::Seconds(10)));
    EXPECT_TRUE(reset.ok()) << reset.status();
  }
  const double six_resets = SecondsSince(start);
  EXPECT_LT(six_resets, 5.0 + 2.0);  // one keepalive detection (at most 4 s), once
  EXPECT_TRUE((*remote)->down(0));
  EXPECT_FALSE((*remote)->down(1));
  // Back: the prober's next health check sees it, and calls reach it again.
  stalled.Resume();
  start = std::chrono::steady_clock::now();
  while ((*remote)->down(0) && SecondsSince(start) < 10) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_FALSE((*remote)->down(0));
  EXPECT_LT(SecondsSince(start), 3.0);

  // A call whose own deadline ends it on a stalled replica makes the replica suspect: one
  // health check without an answer, and it is down for the calls after it.
  ASSERT_TRUE(stalled.Pause());
  bool expired = false;
  for (int i = 0; i < 2 && !expired; ++i) {
    expired = !(*remote)
                   ->Reset(testing::StackTask(20 + i), false, Deadline::In(absl::Milliseconds(300)))
                   .ok();
  }
  EXPECT_TRUE(expired);
  start = std::chrono::steady_clock::now();
  while (!(*remote)->down(0) && SecondsSince(start) < 5) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE((*remote)->down(0));
  start = std::chrono::steady_clock::now();
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(
        (*remote)->Reset(testing::StackTask(30 + i), false, Deadline::In(absl::Seconds(10))).ok());
  }
  EXPECT_LT(SecondsSince(start), 2.0);
  stalled.Resume();
}

// Counts the attempts and fail-overs of a RemoteSimulator.
class CountingObserver : public client::ReplicaObserver {
 public:
  void OnAttempt(const std::string&, absl::StatusCode code) override {
    absl::MutexLock lock(&mu_);
    ++attempts_[code];
  }
  void OnFailover(const std::string&, const std::string&) override {
    absl::MutexLock lock(&mu_);
    ++failovers_;
  }
  int attempts(absl::StatusCode code) {
    absl::MutexLock lock(&mu_);
    return attempts_[code];
  }
  int failovers() {
    absl::MutexLock lock(&mu_);
    return failovers_;
  }

 private:
  absl::Mutex mu_;
  std::map<absl::StatusCode, int> attempts_ ABSL_GUARDED_BY(mu_);
  int failovers_ ABSL_GUARDED_BY(mu_) = 0;
};

TEST_F(HardeningSimTest, AWideBatchIsRefusedBeforeItIsBuiltAndNeverResent) {
  // Before: one 64-state batch of a 200-object wide task (12.8 GB of successors, built before
  // the limits were checked) aborted the replica with std::bad_alloc, and fail-over sent the
  // same batch to the next replica, which aborted too.
  testing::ServerProcess a, b;
  ASSERT_TRUE(a.Start(kBin + "/server/symbolizer-sim", {})) << a.log();
  ASSERT_TRUE(b.Start(kBin + "/server/symbolizer-sim", {})) << b.log();
  CountingObserver observer;
  client::RemoteSimulatorOptions options;
  options.observer = &observer;
  options.max_in_flight = 1;  // the batch as one call
  auto remote = client::RemoteSimulator::Connect({a.address(), b.address()}, options);
  ASSERT_TRUE(remote.ok()) << remote.status();
  const TaskSpec spec = testing::WideTask(200);
  const Deadline deadline = Deadline::In(absl::Seconds(60));
  absl::StatusOr<ResetResult> reset = (*remote)->Reset(spec, false, deadline);
  ASSERT_TRUE(reset.ok()) << reset.status();
  auto successors = (*remote)->Successors(spec, deadline, nullptr);
  ASSERT_TRUE(successors.ok()) << successors.status();
  const std::vector<StateView> batch(64, reset->info.initial.view());
  ExpandResult out;
  const auto start = std::chrono::steady_clock::now();
  const absl::Status status = (*successors)->Expand(batch, out);
  EXPECT_LT(SecondsSince(start), 10.0);
  EXPECT_EQ(status.code(), absl::StatusCode::kResourceExhausted) << status;
  EXPECT_THAT(std::string(status.message()),
              HasSubstr("exceeds the limit of 67108864 (--max_expand_reply_bytes)"));
  EXPECT_THAT(std::string(status.message()), HasSubstr("(after 0 of 64 states)"));
  EXPECT_EQ(observer.attempts(absl::StatusCode::kResourceExhausted), 1);
  EXPECT_EQ(observer.failovers(), 0);
  EXPECT_TRUE(a.Running()) << a.log();
  EXPECT_TRUE(b.Running()) << b.log();
}

// The calls of `method` (e.g. "Step") `simulator` has received.
double Calls(const testing::InProcessSimulator& simulator, const std::string& method) {
  return testing::MetricValue(simulator.metrics(), "grpc_server_call_started_total",
                              {{"grpc_method", "symbolizer.v1.SimulatorService/" + method}});
}

TEST_F(HardeningSimTest, FailOverNeverResendsACallWhoseDeadlinePassed) {
  // Before: fail-over re-sent an expired Reset to the other replica, which then worked for
  // minutes on a call nobody waited for. A call whose deadline passes on a stalled replica must
  // end there, DEADLINE_EXCEEDED, without reaching the healthy one.
  testing::ServerProcess stalled;
  ASSERT_TRUE(stalled.Start(kBin + "/server/symbolizer-sim", {})) << stalled.log();
  testing::InProcessSimulator healthy;
  ASSERT_TRUE(healthy.status().ok()) << healthy.status();
  auto remote = client::RemoteSimulator::Connect({stalled.address(), healthy.address()}, {});
  ASSERT_TRUE(remote.ok()) << remote.status();
  const TaskSpec spec = testing::StackTask(3);
  absl::StatusOr<ResetResult> reset;
  for (int i = 0; i < 2; ++i) {  // round robin: both replicas compile the task
    reset = (*remote)->Reset(spec, false, Deadline::In(absl::Seconds(30)));
    ASSERT_TRUE(reset.ok()) << reset.status();
  }
  ASSERT_EQ(Calls(healthy, "Reset"), 1);
  // One Step on each replica first: the first Step a replica sees by task key misses and is
  // sent again with the spec; later ones are a single call.
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(
        (*remote)->Step(spec, reset->info.initial, 0, Deadline::In(absl::Seconds(30))).ok());
  }
  ASSERT_TRUE(stalled.Pause());
  const double steps_before = Calls(healthy, "Step");
  int expired = 0;
  for (int i = 0; i < 2; ++i) {  // round robin: one of the two starts on the stalled replica
    const auto start = std::chrono::steady_clock::now();
    // Shorter than the attempt timeout (5 s): the caller's deadline ends the first attempt.
    absl::StatusOr<std::optional<State>> next =
        (*remote)->Step(spec, reset->info.initial, 0, Deadline::In(absl::Seconds(2)));
    if (!next.ok()) {
      EXPECT_EQ(next.status().code(), absl::StatusCode::kDeadlineExceeded) << next.status();
      EXPECT_LT(SecondsSince(start), 4.5);  // the deadline ended it, not the 5 s attempt timeout
      ++expired;
    }
  }
  stalled.Resume();
  EXPECT_EQ(expired, 1);
  // Only the call that started on the healthy replica reached it.
  EXPECT_EQ(Calls(healthy, "Step") - steps_before, 1);
}

}  // namespace
}  // namespace symbolizer
