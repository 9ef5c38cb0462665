// The worlds as a user meets them through the `symbolizer` binary and the Reset RPC: physics scenes
// at benchmark scale plan, the scene worlds of one domain accept and refuse the same initial states
// with the same message, and viplan-household shows its completed initial state as PDDL (render
// --format pddl, Reset's completed_problem_pddl) that a plan can be checked on.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "client/simulator_client.h"
#include "core/util/file_io.h"
#include "gmock/gmock.h"
#include "grpcpp/create_channel.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "server/embedded/embedded_services.h"
#include "tests/testing/command.h"
#include "tests/testing/test_files.h"

namespace symbolizer {
namespace {

using ::testing::HasSubstr;

const std::string kData = std::string(SYMBOLIZER_SHARED_DIR) + "/data/";

std::string TempPath(const std::string& name) {
  return absl::StrCat(::testing::TempDir(), "/worlds_cli_test_", getpid(), "_", name);
}

CommandRun Symbolizer(const std::string& args) {
  return RunCommand(absl::StrCat(SYMBOLIZER_BINARY_DIR, "/client/symbolizer ", args));
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = TempPath(name);
  EXPECT_TRUE(WriteFile(path, text).ok());
  return path;
}

// Plans `problem` in `world` (built-in domain) and returns the JSON answer.
nlohmann::json PlanJson(const std::string& world, const std::string& problem_path) {
  CommandRun run = Symbolizer(
      absl::StrCat("plan --world ", world, " --problem ", problem_path, " --format json"));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << run.out << run.err;
  return j;
}

// Blocks b1..bN: towers of the given heights, bottom block first.
std::string TowersProblem(const std::vector<int>& heights, const std::string& goal) {
  std::vector<std::string> names, init = {"(handempty)"};
  for (int height : heights) {
    for (int level = 0; level < height; ++level) {
      names.push_back(absl::StrCat("b", names.size() + 1));
      init.push_back(level == 0
                         ? absl::StrCat("(ontable ", names.back(), ")")
                         : absl::StrCat("(on ", names.back(), " ", names[names.size() - 2], ")"));
    }
    init.push_back(absl::StrCat("(clear ", names.back(), ")"));
  }
  return absl::StrCat("(define (problem towers) (:domain blocks) (:objects ",
                      absl::StrJoin(names, " "), " - block) (:init ", absl::StrJoin(init, " "),
                      ") (:goal ", goal, "))");
}

TEST(WorldsCliTest, PhysicsPlansOnTallTowersAndLargeScenes) {
  // 40 blocks in two towers of 20: the top of one goes onto the other, a 21-block tower.
  nlohmann::json j = PlanJson("bullet-blocks",
                              WriteTemp("towers40.pddl", TowersProblem({20, 20}, "(on b20 b40)")));
  EXPECT_EQ(j.value("outcome", ""), "SOLVED") << j.dump();
  EXPECT_TRUE(j.value("validated", false));
  EXPECT_EQ(j["plan"].size(), 2u) << j.dump();
  // A 24-block tower takes a 25th block.
  j = PlanJson("bullet-blocks", WriteTemp("tower25.pddl", TowersProblem({24, 1}, "(on b25 b24)")));
  EXPECT_EQ(j.value("outcome", ""), "SOLVED") << j.dump();
  EXPECT_EQ(j["plan"].size(), 2u) << j.dump();
  // Hanoi with 15 disks: the smallest disk to the last peg.
  std::vector<std::string> disks, init;
  for (int d = 1; d <= 15; ++d) disks.push_back(absl::StrCat("d", d));
  for (int a = 0; a < 15; ++a) {
    for (const char* peg : {"peg1", "peg2", "peg3"})
      init.push_back(absl::StrCat("(smaller ", peg, " ", disks[a], ")"));
    for (int b = 0; b < a; ++b)
      init.push_back(absl::StrCat("(smaller ", disks[a], " ", disks[b], ")"));
    init.push_back(a == 14 ? "(on d15 peg1)"
                           : absl::StrCat("(on ", disks[a], " ", disks[a + 1], ")"));
  }
  const std::string problem =
      absl::StrCat("(define (problem hanoi15) (:domain hanoi) (:objects peg1 peg2 peg3 ",
                   absl::StrJoin(disks, " "), ") (:init ", absl::StrJoin(init, " "),
                   " (clear d1) (clear peg2) (clear peg3)) (:goal (on d1 peg3)))");
  j = PlanJson("bullet-hanoi", WriteTemp("hanoi15.pddl", problem));
  EXPECT_EQ(j.value("outcome", ""), "SOLVED") << j.dump();
  EXPECT_EQ(j["plan"].size(), 1u) << j.dump();
}

// One acceptance rule: a PDDLGym init that states (clear c) while d is on c is refused by every
// scene world of the domain with one message; the generic pddl world, which has no scene, accepts
// it as PDDL (docs/worlds.md).
TEST(WorldsCliTest, SceneWorldsOfADomainRefuseTheSameInitWithTheSameMessage) {
  struct Case {
    std::string problem, needle, pddl_domain;
    std::vector<std::string> worlds;
  };
  const std::vector<Case> cases = {
      {absl::StrReplaceAll(ReadTestFile(kData + "pddlgym/blocks/problem1.pddl"),
                           {{"(ontable d)", "(on d c)"}}),
       "(clear c) is stated but c has a block on it",
       kData + "pddlgym/blocks.pddl",
       {"sprite-blocks", "bullet-blocks"}},
      {absl::StrReplaceAll(ReadTestFile(kData + "pddlgym/hanoi_operator_actions/problem1.pddl"),
                           {{"(clear d1)", "(clear d1) (clear d2)"}}),
       "(clear d2) is stated but d2 has a disk on it",
       kData + "pddlgym/hanoi_operator_actions.pddl",
       {"sprite-hanoi", "sprite-hanoi-color", "bullet-hanoi"}},
  };
  for (const Case& c : cases) {
    const std::string problem = WriteTemp("bad_init.pddl", c.problem);
    for (const std::string& world : c.worlds) {
      CommandRun run = Symbolizer(absl::StrCat("render --world ", world, " --problem ", problem,
                                               " --out ", TempPath("bad.png")));
      EXPECT_EQ(run.exit_code, 1) << world;
      EXPECT_THAT(run.err, HasSubstr(c.needle)) << world;
    }
    CommandRun pddl =
        Symbolizer(absl::StrCat("render --world pddl --domain ", c.pddl_domain, " --problem ",
                                problem, " --out ", TempPath("bad.txt")));
    EXPECT_EQ(pddl.exit_code, 0) << pddl.err;
  }
}

TEST(WorldsCliTest, TextWorldIntoAnImageFileIsRefused) {
  const std::string out = TempPath("text-world.png");
  CommandRun run = Symbolizer(absl::StrCat("render --world pddl --domain ", kData,
                                           "pddlgym/blocks.pddl --problem ", kData,
                                           "pddlgym/blocks/problem1.pddl --out ", out));
  EXPECT_NE(run.exit_code, 0);
  EXPECT_THAT(run.err, HasSubstr("renders text, not images"));
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(WorldsCliTest, AnOutputPathInAMissingFolderIsRefusedAndNoFolderIsMade) {
  // Before: a mistyped --out silently made every missing folder on the way (at / as root).
  const std::string missing = TempPath("no-such-folder");
  CommandRun run = Symbolizer(absl::StrCat("render --world sprite-blocks --problem ", kData,
                                           "pddlgym/blocks/problem1.pddl --out ", missing,
                                           "/deeper/initial.png"));
  EXPECT_NE(run.exit_code, 0);
  EXPECT_THAT(run.err, HasSubstr("folder '" + missing + "/deeper' does not exist"));
  EXPECT_FALSE(std::filesystem::exists(missing));
}

TEST(WorldsCliTest, HouseholdCompletedInitialStateAsPddl) {
  const std::string domain = kData + "viplan/household/domain.pddl";
  const std::string task = kData + "viplan/household/simple/cleaning_out_drawers_simple.pddl";
  const std::string out = TempPath("completed.pddl");
  CommandRun render = Symbolizer(absl::StrCat("render --world viplan-household --problem ", task,
                                              " --format pddl --out ", out));
  ASSERT_EQ(render.exit_code, 0) << render.err;
  const std::string completed = ReadTestFile(out);
  // The completion adds the agent's position; the task's own atoms stay.
  EXPECT_THAT(completed, HasSubstr("(reachable "));
  EXPECT_EQ(ReadTestFile(task).find("(reachable "), std::string::npos);

  // The completed problem is plain PDDL: the generic world plans it, and the household world's plan
  // for the task replays on it.
  CommandRun on_completed = Symbolizer(
      absl::StrCat("plan --world pddl --domain ", domain, " --problem ", out, " --format json"));
  ASSERT_EQ(on_completed.exit_code, 0) << on_completed.err;
  nlohmann::json household = PlanJson("viplan-household", task);
  ASSERT_EQ(household.value("outcome", ""), "SOLVED") << household.dump();
  std::vector<std::string> steps;
  for (const auto& step : household["plan"]) steps.push_back(step.get<std::string>());
  const std::string plan = WriteTemp("household_plan.txt", absl::StrJoin(steps, "\n"));
  CommandRun replay =
      Symbolizer(absl::StrCat("render --world pddl --domain ", domain, " --problem ", out,
                              " --plan ", plan, " --out ", TempPath("replay.txt")));
  EXPECT_EQ(replay.exit_code, 0) << replay.err;

  // Reset's answer over gRPC carries the same text; worlds that start from the given :init leave
  // the field empty.
  absl::StatusOr<std::unique_ptr<server::EmbeddedServices>> services =
      server::EmbeddedServices::Start({});
  ASSERT_TRUE(services.ok()) << services.status();
  client::SimulatorClient client(
      grpc::CreateChannel((*services)->simulator_address(), grpc::InsecureChannelCredentials()));
  absl::StatusOr<ResetResult> reset = client.Reset(
      TaskSpec{"viplan-household", "", ReadTestFile(task), ""}, false, Deadline::Infinite());
  ASSERT_TRUE(reset.ok()) << reset.status();
  EXPECT_EQ(reset->completed_problem_pddl, completed);
  reset = client.Reset(TaskSpec{"bullet-blocks", "", TowersProblem({2}, "(on b1 b2)"), ""}, false,
                       Deadline::Infinite());
  ASSERT_TRUE(reset.ok()) << reset.status();
  EXPECT_TRUE(reset->completed_problem_pddl.empty());

  // --format pddl elsewhere writes the problem as given; other formats are refused.
  const std::string blocks = kData + "pddlgym/blocks/problem1.pddl";
  render = Symbolizer(absl::StrCat("render --world sprite-blocks --problem ", blocks,
                                   " --format pddl --out ", out));
  ASSERT_EQ(render.exit_code, 0) << render.err;
  EXPECT_EQ(ReadTestFile(out), ReadTestFile(blocks));
  render = Symbolizer(absl::StrCat("render --world sprite-blocks --problem ", blocks,
                                   " --format yaml --out ", out));
  EXPECT_EQ(render.exit_code, 1);
  EXPECT_THAT(render.err, HasSubstr("expected text (the observation) or pddl"));
}

}  // namespace
}  // namespace symbolizer
