// The `symbolizer` binary as a user runs it: `plan --format json` (embedded and against a
// planner address), text output, exit codes 0 / 1 / 2, and PDDL errors naming the real file.
#include <sys/wait.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "server/embedded/embedded_services.h"

namespace symbolizer {
namespace {

using ::testing::HasSubstr;

const std::string kData = std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/";
const std::string kCli = std::string(SYMBOLIZER_BINARY_DIR) + "/client/symbolizer";

struct CliRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/cli_test_" + std::to_string(getpid()) + "_" + name;
}

CliRun Symbolizer(const std::string& args) {
  const std::string err_path = TempPath("stderr.txt");
  const std::string command = kCli + " " + args + " 2>" + err_path;
  CliRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) run.out.append(buffer, n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.err = Slurp(err_path);
  return run;
}

std::string Blocks(const std::string& problem) {
  return "--domain " + kData + "blocks.pddl --problem " + kData + "blocks/" + problem;
}

void ExpectSolvedJson(const CliRun& run) {
  ASSERT_EQ(run.exit_code, 0) << run.err;
  nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << run.out;
  EXPECT_EQ(j.value("outcome", ""), "SOLVED");
  EXPECT_TRUE(j.value("validated", false));
  ASSERT_TRUE(j.contains("plan") && j["plan"].is_array());
  ASSERT_FALSE(j["plan"].empty());
  for (const auto& step : j["plan"]) {
    ASSERT_TRUE(step.is_string());
    EXPECT_EQ(step.get<std::string>().front(), '(');
    EXPECT_EQ(step.get<std::string>().back(), ')');
  }
  ASSERT_TRUE(j.contains("stats") && j["stats"].is_object());
  EXPECT_GT(j["stats"].value("expanded", 0), 0);
  EXPECT_GT(j["stats"].value("generated", 0), 0);
  EXPECT_TRUE(j["stats"].contains("search_seconds"));
}

TEST(CliTest, PlanJsonEmbedded) { ExpectSolvedJson(Symbolizer("plan " + Blocks("problem1.pddl") + " --format json")); }

TEST(CliTest, PlanJsonThroughAPlannerAddress) {
  absl::StatusOr<std::unique_ptr<server::EmbeddedServices>> services =
      server::EmbeddedServices::Start(server::EmbeddedOptions());
  ASSERT_TRUE(services.ok()) << services.status();
  CliRun run = Symbolizer("plan " + Blocks("problem3.pddl") + " --format=json --planner " +
                       (*services)->planner_address() + " --progress");
  ExpectSolvedJson(run);
  nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
  EXPECT_EQ(j.value("planner", ""), (*services)->planner_address());
}

TEST(CliTest, PlanWithLocalPlannerAndRemoteSimulatorAndGrounder) {
  absl::StatusOr<std::unique_ptr<server::EmbeddedServices>> services =
      server::EmbeddedServices::Start(server::EmbeddedOptions());
  ASSERT_TRUE(services.ok()) << services.status();
  const std::string sim = (*services)->simulator_address();
  ExpectSolvedJson(Symbolizer("plan " + Blocks("problem1.pddl") + " --format json --sim " + sim +
                              " --sim " + sim + " --grounder " + (*services)->grounder_address()));
  // A simulator nobody listens on is an error (exit 2), not a hang.
  CliRun dead = Symbolizer("plan " + Blocks("problem1.pddl") +
                           " --sim 127.0.0.1:1 --deadline 20 --grounder " +
                           (*services)->grounder_address());
  EXPECT_EQ(dead.exit_code, 2);
  EXPECT_THAT(dead.err, HasSubstr("UNAVAILABLE"));
}

TEST(CliTest, PlanTextShowsOutcomePlanAndValidation) {
  CliRun run = Symbolizer("plan " + Blocks("problem1.pddl"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("outcome: SOLVED"));
  EXPECT_THAT(run.out, HasSubstr("   1. ("));
  EXPECT_THAT(run.out, HasSubstr("validated: yes"));
  EXPECT_THAT(run.out, HasSubstr("expanded"));
}

TEST(CliTest, BudgetExhaustedExitsOne) {
  CliRun run = Symbolizer("plan " + Blocks("problem5.pddl") + " --format json --max_expansions 1");
  EXPECT_EQ(run.exit_code, 1) << run.err;
  nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << run.out;
  EXPECT_EQ(j.value("outcome", ""), "BUDGET_EXHAUSTED");
  EXPECT_TRUE(j["plan"].empty());
}

TEST(CliTest, MalformedPddlExitsTwoNamingTheFile) {
  const std::string domain = TempPath("broken_domain.pddl");
  {
    std::ofstream out(domain);
    out << "(define (domain blocks)\n  (:requirements :strips)\n  (:predicates (on ?x ?y)\n";
  }
  CliRun run = Symbolizer("plan --domain " + domain + " --problem " + kData +
                       "blocks/problem1.pddl --format json");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr(domain + ":"));
  EXPECT_TRUE(run.out.empty()) << run.out;
}

TEST(CliTest, BadInvocationsExitTwo) {
  EXPECT_EQ(Symbolizer("plan --problem " + kData + "blocks/problem1.pddl").exit_code, 2);
  EXPECT_EQ(Symbolizer("plan " + Blocks("problem1.pddl") + " --no_such_flag 3").exit_code, 2);
  EXPECT_EQ(Symbolizer("plan " + Blocks("problem1.pddl") + " --format yaml").exit_code, 2);
  EXPECT_EQ(Symbolizer("plan --domain /no/such/file.pddl --problem /no/such/p.pddl").exit_code, 2);
  CliRun world = Symbolizer("plan " + Blocks("problem1.pddl") + " --world no-such-world");
  EXPECT_EQ(world.exit_code, 2);
  EXPECT_THAT(world.err, HasSubstr("no-such-world"));
  EXPECT_EQ(Symbolizer("frobnicate").exit_code, 2);
  EXPECT_EQ(Symbolizer("").exit_code, 2);
}

TEST(CliTest, ListsEnginesAndWorlds) {
  CliRun engines = Symbolizer("engines");
  ASSERT_EQ(engines.exit_code, 0) << engines.err;
  EXPECT_THAT(engines.out, HasSubstr("symbolizer"));
  CliRun worlds = Symbolizer("worlds --format json");
  ASSERT_EQ(worlds.exit_code, 0) << worlds.err;
  nlohmann::json j = nlohmann::json::parse(worlds.out, nullptr, false);
  ASSERT_TRUE(j.is_array()) << worlds.out;
  bool has_pddl = false;
  for (const auto& w : j) has_pddl |= w.value("name", "") == "pddl";
  EXPECT_TRUE(has_pddl);
}

}  // namespace
}  // namespace symbolizer
