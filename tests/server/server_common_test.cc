// server/common pieces that need no network: the one status mapping, repeated-flag merging, the
// bounded worker pool; and the CLI's rewriting of PDDL source labels into file paths.
#include <atomic>
#include <string>
#include <vector>

#include "absl/synchronization/notification.h"
#include "client/cli/flags.h"
#include "core/util/command_line.h"
#include "gtest/gtest.h"
#include "server/common/server_runner.h"
#include "server/common/status.h"
#include "server/common/worker_pool.h"

namespace symbolizer {
namespace {

TEST(ToGrpcStatusTest, KeepsCodeAndMessageAndTruncates) {
  EXPECT_TRUE(server::ToGrpcStatus(absl::OkStatus()).ok());
  grpc::Status s = server::ToGrpcStatus(absl::InvalidArgumentError("domain:1:2: bad"));
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message(), "domain:1:2: bad");
  EXPECT_EQ(server::ToGrpcStatus(absl::NotFoundError("x")).error_code(),
            grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(server::ToGrpcStatus(absl::ResourceExhaustedError("x")).error_code(),
            grpc::StatusCode::RESOURCE_EXHAUSTED);
  grpc::Status long_one = server::ToGrpcStatus(absl::InternalError(std::string(100000, 'x')));
  EXPECT_LE(long_one.error_message().size(), server::kMaxStatusMessageBytes + 3);
}

TEST(MergeRepeatedFlagTest, JoinsEveryOccurrenceIntoTheFirst) {
  std::vector<std::string> args = {"bin", "--sim",     "a:1",   "--listen",
                                   "x:2", "--sim=b:2", "--sim", "c:3"};
  std::vector<std::string> merged = MergeRepeatedFlag(args, "sim");
  EXPECT_EQ(merged, (std::vector<std::string>{"bin", "--sim=a:1,b:2,c:3", "--listen", "x:2"}));
  std::vector<std::string> none = {"bin", "--similar=1"};
  EXPECT_EQ(MergeRepeatedFlag(none, "sim"), none);
}

int accepted_ = 0;

TEST(WorkerPoolTest, RefusesBeyondWorkersPlusQueue) {
  absl::Notification release;
  std::atomic<int> ran{0};
  {
    server::WorkerPool pool(1, 1);
    auto job = [&] {
      release.WaitForNotification();
      ++ran;
    };
    int accepted = 0;
    for (int i = 0; i < 8; ++i) accepted += pool.TrySubmit(job) ? 1 : 0;
    // One worker plus one queue slot: at most two jobs are held, the rest are refused at once
    // (none can finish before `release`).
    EXPECT_EQ(accepted, 2);
    release.Notify();
    accepted_ = accepted;
  }
  // The destructor ran every accepted job.
  EXPECT_EQ(ran.load(), accepted_);
}

TEST(CliFlagsTest, PddlSourceLabelsBecomeFilePaths) {
  EXPECT_EQ(cli::WithFilePaths("domain:3:7: expected ')'", "/d/blocks.pddl", "/p/p1.pddl"),
            "/d/blocks.pddl:3:7: expected ')'");
  EXPECT_EQ(cli::WithFilePaths("compiling: problem:12:1: unknown object", "d", "/p/p1.pddl"),
            "compiling: /p/p1.pddl:12:1: unknown object");
  // Words that merely contain the label, or lack a position, stay.
  EXPECT_EQ(cli::WithFilePaths("subdomain:3:7: x", "D", "P"), "subdomain:3:7: x");
  EXPECT_EQ(cli::WithFilePaths("problem: none", "D", "P"), "problem: none");
}

}  // namespace
}  // namespace symbolizer
