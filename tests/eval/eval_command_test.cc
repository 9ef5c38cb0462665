// The `symbolizer-eval` binary end to end: prodg JSON keys, planning on a small suite with a
// report folder, and exit code 2 for bad input. Runs the real executable in a child process.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "absl/strings/str_cat.h"
#include "client/eval/eval_io.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"

namespace symbolizer::eval {
namespace {

namespace fs = std::filesystem;

struct ExecResult {
  int code = -1;
  std::string out;
};

ExecResult Exec(const std::string& args) {
  const std::string cmd =
      absl::StrCat(SYMBOLIZER_BINARY_DIR, "/client/symbolizer-eval ", args, " 2>/dev/null");
  ExecResult run;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) run.out.append(buf.data(), n);
  const int status = pclose(pipe);
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

const std::string kData = std::string(SYMBOLIZER_SHARED_DIR) + "/data";

TEST(EvalCommandTest, ProdgJsonHasTheIssueKeys) {
  const fs::path dir = fs::temp_directory_path() /
                       absl::StrCat("eval_command_test_", ::testing::UnitTest::GetInstance()->random_seed());
  const std::string truth = kData + "/prodg/hanoi/problems/problem2.pddl";
  ASSERT_TRUE(WriteTextFile((dir / "pairs.tsv").string(), absl::StrCat(truth, "\t", truth, "\n")).ok());
  ExecResult run = Exec(absl::StrCat("prodg --domain ", kData, "/prodg/hanoi/domain.pddl --pairs ",
                              (dir / "pairs.tsv").string(), " --format json"));
  ASSERT_EQ(run.code, 0) << run.out;
  nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << run.out;
  for (const char* key : {"objects_f1_micro", "init_f1_micro", "goal_f1_micro", "objects_f1_macro",
                          "init_f1_macro", "goal_f1_macro", "parsed", "plan_found",
                          "plan_valid_on_truth"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_DOUBLE_EQ(j[key].get<double>(), 1.0) << key;
  }
  EXPECT_EQ(j["pairs"].get<int>(), 1);

  // Planning with --suite/--out aliases: a report folder with the tables.
  ExecResult planning = Exec(absl::StrCat("planning --suite viplan-household --instances 2 --grounding oracle --out ",
                                   (dir / "out").string(), " --data ", kData));
  EXPECT_EQ(planning.code, 0) << planning.out;
  EXPECT_THAT(planning.out, ::testing::HasSubstr("| viplan-household | 2 | 1.00 (2/2) |"));
  EXPECT_TRUE(fs::exists(dir / "out" / "report.md"));
  EXPECT_TRUE(fs::exists(dir / "out" / "results.json"));
  fs::remove_all(dir);
}

TEST(EvalCommandTest, BadInputExitsWithTwo) {
  EXPECT_EQ(Exec("prodg --pairs /nonexistent.tsv").code, 2);  // no --domain
  EXPECT_EQ(Exec(absl::StrCat("prodg --domain ", kData, "/prodg/hanoi/domain.pddl --pairs /nonexistent.tsv")).code, 2);
  EXPECT_EQ(Exec("planning --suite nope").code, 2);
  EXPECT_EQ(Exec("planning --noise-rates 0,2").code, 2);
  EXPECT_EQ(Exec("frobnicate").code, 2);
}

}  // namespace
}  // namespace symbolizer::eval
