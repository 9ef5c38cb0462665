// The `symbolizer-eval` binary end to end: prodg JSON keys, planning on a small suite with a
// report folder, and exit code 2 for bad input. Runs the real executable in a child process.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/util/file_io.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/grounding/fake_vlm_server.h"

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
  ASSERT_TRUE(WriteFile((dir / "pairs.tsv").string(), absl::StrCat(truth, "\t", truth, "\n")).ok());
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

TEST(EvalCommandTest, GroundingPrintsPerDomainF1AsJsonAndWritesTheReport) {
  const fs::path dir = fs::temp_directory_path() /
                       absl::StrCat("eval_grounding_cmd_", ::testing::UnitTest::GetInstance()->random_seed());
  ExecResult run = Exec(absl::StrCat("grounding --data ", kData, "/prodg --grounding oracle --format json --out ",
                                     (dir / "out").string()));
  ASSERT_EQ(run.code, 0) << run.out;
  nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << run.out;
  ASSERT_EQ(j["domains"].size(), 4u);  // three domains and "all"
  for (const auto& d : j["domains"]) {
    for (const char* variant : {"strict", "lenient"}) {
      for (const char* part : {"objects", "atoms", "goal"}) {
        EXPECT_DOUBLE_EQ(d[variant][part]["f1"].get<double>(), 1.0) << d["domain"] << variant << part;
      }
    }
  }
  EXPECT_EQ(j["instances"].size(), 21u);
  absl::StatusOr<std::string> md = ReadFile((dir / "out" / "report.md").string());
  ASSERT_TRUE(md.ok());
  EXPECT_THAT(*md, ::testing::HasSubstr("| all | 21 | 1.000 | 1.000 | 1.000 |"));
  EXPECT_TRUE(fs::exists(dir / "out" / "results.json"));

  // Noise on the atoms only, markdown by default.
  ExecResult noisy = Exec(absl::StrCat("grounding --data ", kData,
                                       "/prodg --domains hanoi --grounding noisy --noise_drop 0.5 --seed 2"));
  EXPECT_EQ(noisy.code, 0);
  EXPECT_THAT(noisy.out, ::testing::HasSubstr("| hanoi | 7 | 1.000 | 0."));
  fs::remove_all(dir);
}

TEST(EvalCommandTest, VlmPlanBaselineThroughTheCommand) {
  // The model answers an empty plan: a failure per instance (exit 1), not an error.
  symbolizer::testing::FakeVlmServer server([](const symbolizer::testing::ReceivedRequest& r) {
    if (r.path != "/v1/chat/completions") return symbolizer::testing::FakeResponse{404, {}, "{}"};
    nlohmann::json reply = {
        {"choices", nlohmann::json::array({{{"message", {{"role", "assistant"}, {"content", R"({"plan": []})"}}},
                                            {"finish_reason", "stop"}}})}};
    return symbolizer::testing::FakeResponse{200, {}, reply.dump()};
  });
  const std::string key = absl::StrCat(::testing::TempDir(), "/eval_cmd_key_", getpid());
  std::ofstream(key) << "sk";
  ExecResult run = Exec(absl::StrCat(
      "planning --suite viplan-blocks --instances 2 --baseline symbolizer,vlm-plan --provider openai "
      "--base-url ", server.url(), "/v1 --model m --api-key-file ", key, " --format json --data ", kData));
  EXPECT_EQ(run.code, 1) << run.out;
  nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << run.out;
  ASSERT_EQ(j["results"].size(), 4u);
  int vlm_plan = 0;
  for (const auto& r : j["results"]) {
    if (r["method"] == "vlm-plan") {
      ++vlm_plan;
      EXPECT_FALSE(r["success"].get<bool>());
      EXPECT_EQ(r["error"], "");
      EXPECT_EQ(r["vlm_calls"], 1);
    } else {
      EXPECT_TRUE(r["success"].get<bool>());
    }
  }
  EXPECT_EQ(vlm_plan, 2);
  EXPECT_EQ(server.request_count(), 2);
}

// Every suite takes its problems from --data: a scratch folder in ViPlan's layout with a split
// that is not shipped ("medium", "hard") runs exactly those problems, not the built-in ones.
TEST(EvalCommandTest, ViplanSuitesRunTheProblemsOfTheDataFolder) {
  const fs::path dir = fs::temp_directory_path() /
                       absl::StrCat("eval_suite_data_", ::testing::UnitTest::GetInstance()->random_seed());
  const fs::path blocks = dir / "viplan" / "blocksworld", household = dir / "viplan" / "household";
  fs::create_directories(blocks / "problems" / "medium");
  fs::create_directories(household / "hard");
  const fs::path shipped = fs::path(kData) / "viplan";
  fs::copy_file(shipped / "blocksworld" / "domain.pddl", blocks / "domain.pddl");
  fs::copy_file(shipped / "blocksworld" / "problems" / "simple" / "simple_problem_3.pddl",
                blocks / "problems" / "medium" / "scratch_a.pddl");
  fs::copy_file(shipped / "blocksworld" / "problems" / "simple" / "simple_problem_7.pddl",
                blocks / "problems" / "medium" / "scratch_b.pddl");
  fs::copy_file(shipped / "household" / "domain.pddl", household / "domain.pddl");
  fs::copy_file(shipped / "household" / "simple" / "sorting_books_simple.pddl",
                household / "hard" / "scratch_books.pddl");

  ExecResult run = Exec(absl::StrCat("planning --suite viplan-blocks,viplan-household ",
                                     "--grounding oracle --format json --data ", dir.string(),
                                     " --out ", (dir / "out").string()));
  EXPECT_EQ(run.code, 0) << run.out;
  nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << run.out;
  std::vector<std::string> names, groups;
  for (const auto& row : j["results"]) {
    names.push_back(row["name"].get<std::string>());
    groups.push_back(row["group"].get<std::string>());
    EXPECT_TRUE(row["success"].get<bool>()) << row.dump();
  }
  EXPECT_THAT(names, ::testing::ElementsAre("medium/scratch_a", "medium/scratch_b",
                                            "hard/scratch_books"));
  EXPECT_THAT(groups, ::testing::ElementsAre("ViPlan Blocksworld (medium)",
                                             "ViPlan Blocksworld (medium)", "ViPlan Household (hard)"));
  // Table 6 reports them by split.
  const std::string report = ReadFile((dir / "out" / "report.md").string()).value_or("");
  EXPECT_THAT(report, ::testing::HasSubstr("| Blocksworld | not run | 1.00 (2/2) | not run |"));
  EXPECT_THAT(report, ::testing::HasSubstr("| Household | not run | not run | 1.00 (1/1) |"));

  // Without data for a suite, its world's built-in examples run (ViPlan's simple split).
  ExecResult builtin = Exec(absl::StrCat("planning --suite viplan-household --instances 1 ",
                                         "--grounding oracle --format json --data ",
                                         (dir / "nothing").string()));
  EXPECT_EQ(builtin.code, 0) << builtin.out;
  EXPECT_THAT(builtin.out, ::testing::HasSubstr("\"ViPlan Household (simple)\""));
  fs::remove_all(dir);
}

TEST(EvalCommandTest, BadInputExitsWithTwo) {
  EXPECT_EQ(Exec("planning --baseline nope").code, 2);
  EXPECT_EQ(Exec("planning --baseline vlm-plan --model m").code, 2);  // no base URL
  EXPECT_EQ(Exec("grounding --data /nonexistent").code, 2);
  EXPECT_EQ(Exec(absl::StrCat("grounding --data ", kData, "/prodg --grounding vlm")).code, 2);
  EXPECT_EQ(Exec("prodg --pairs /nonexistent.tsv").code, 2);  // no --domain
  EXPECT_EQ(Exec(absl::StrCat("prodg --domain ", kData, "/prodg/hanoi/domain.pddl --pairs /nonexistent.tsv")).code, 2);
  EXPECT_EQ(Exec("planning --suite nope").code, 2);
  EXPECT_EQ(Exec("planning --noise-rates 0,2").code, 2);
  EXPECT_EQ(Exec("frobnicate").code, 2);
}

}  // namespace
}  // namespace symbolizer::eval
