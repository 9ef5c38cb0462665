// The planning harness end to end on a few real instances: oracle grounding succeeds by replay
// in the true world; heavy noise makes the grounded problem wrong and the true replay catches it;
// a plan that does not reach the true goal is not a success; the reports and plots are written.
#include "client/eval/runner.h"

#include <filesystem>

#include "absl/strings/str_cat.h"
#include "client/eval/plot.h"
#include "client/eval/replay.h"
#include "client/eval/report.h"
#include "client/eval/suites.h"
#include "core/grounding/grounder_factory.h"
#include "core/util/file_io.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/simulator.h"

namespace symbolizer::eval {
namespace {

namespace fs = std::filesystem;

class RunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sim::RegisterBuiltinWorlds(registry_);
    simulator_ = std::make_unique<sim::Simulator>(registry_);
    options_.data_dir = std::string(SYMBOLIZER_SHARED_DIR) + "/data";
    options_.max_instances = 2;
    config_.budget.max_expansions = 200000;
  }

  std::vector<Instance> Suite(const std::string& name) {
    absl::StatusOr<std::vector<Instance>> suite = BuildSuite(name, options_, registry_);
    EXPECT_TRUE(suite.ok()) << suite.status();
    return suite.value_or(std::vector<Instance>{});
  }
  std::unique_ptr<Grounder> MakeOracle(double noise = -1) {
    GrounderConfig c;
    if (noise >= 0) {
      c.backend = "noisy";
      c.noise.drop_atom_rate = noise;
      c.noise.spurious_atom_rate = noise;
      c.noise.seed = 7;
    }
    absl::StatusOr<std::unique_ptr<Grounder>> g = MakeGrounder(c);
    EXPECT_TRUE(g.ok()) << g.status();
    return std::move(g).value();
  }

  sim::WorldRegistry registry_;
  std::unique_ptr<sim::Simulator> simulator_;
  SuiteOptions options_;
  RunConfig config_;
};

TEST_F(RunnerTest, UnknownSuiteIsAnError) {
  absl::StatusOr<std::vector<Instance>> suite = BuildSuite("nope", options_, registry_);
  EXPECT_EQ(suite.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(suite.status().message(), ::testing::HasSubstr("viplan-blocks"));
}

TEST_F(RunnerTest, OracleSolvesSpriteViplanAndProdgInstancesByTrueReplay) {
  std::unique_ptr<Grounder> oracle = MakeOracle();
  std::vector<Instance> instances = Suite("sprite-blocks");
  for (const char* more : {"viplan-blocks", "prodg"}) {
    for (Instance& i : Suite(more)) instances.push_back(std::move(i));
  }
  ASSERT_EQ(instances.size(), 10u);  // 2 sprite, 2 viplan, prodg: 2 per domain
  std::vector<InstanceResult> results;
  for (const Instance& instance : instances) {
    InstanceResult r = RunInstance(instance, *oracle, *simulator_, config_);
    EXPECT_TRUE(r.success) << r.suite << " " << r.name << ": " << r.error << r.failure;
    EXPECT_TRUE(r.valid_on_generated) << r.name;
    EXPECT_GT(r.plan_length, 0) << r.name;
    EXPECT_DOUBLE_EQ(r.atoms.F1(), 1.0) << r.name;
    EXPECT_DOUBLE_EQ(r.objects.F1(), 1.0) << r.name;
    EXPECT_DOUBLE_EQ(r.goal.F1(), 1.0) << r.name;
    EXPECT_GT(r.size, 0);
    results.push_back(std::move(r));
  }
  const std::vector<Summary> groups = Summarize(results, GroupKey);
  ASSERT_EQ(groups.size(), 5u);  // PDDLGym Blocks, ViPlan, ProDG Blocks / Cooking / Hanoi
  for (const Summary& s : groups) EXPECT_DOUBLE_EQ(s.success_rate(), 1.0) << s.key;

  const fs::path out =
      fs::temp_directory_path() /
      absl::StrCat("eval_runner_test_", ::testing::UnitTest::GetInstance()->random_seed());
  RunInfo info;
  info.command = "test";
  ASSERT_TRUE(WriteReport(out.string(), results, info, /*sweep=*/false).ok());
  absl::StatusOr<std::string> md = ReadFile((out / "report.md").string());
  ASSERT_TRUE(md.ok());
  EXPECT_THAT(*md, ::testing::HasSubstr("| ProDG Blocks | 1.00 (2/2) | 1.00 (2/2) |"));
  EXPECT_THAT(*md, ::testing::HasSubstr("| PDDLGym Blocks | 1.00 (2/2) |"));
  absl::StatusOr<std::string> png = ReadFile((out / "search_time_vs_size.png").string());
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png->substr(1, 3), "PNG");
  fs::remove_all(out);
}

TEST_F(RunnerTest, HeavyNoiseLowersGroundingF1AndTheTrueReplayJudgesThePlan) {
  std::unique_ptr<Grounder> noisy = MakeOracle(0.5);
  int failures = 0;
  std::vector<Instance> instances = Suite("viplan-blocks");
  for (const Instance& instance : instances) {
    InstanceResult r = RunInstance(instance, *noisy, *simulator_, config_);
    EXPECT_LT(r.atoms.F1(), 1.0) << r.name;
    // A plan valid for the grounded problem need not work in the true world; success is only
    // ever the true replay.
    if (!r.success) ++failures;
    if (r.success) {
      EXPECT_TRUE(r.failure.empty());
    }
  }
  EXPECT_GT(failures, 0);
}

TEST_F(RunnerTest, ReplayRejectsPlansThatMissTheTrueGoal) {
  std::vector<Instance> instances = Suite("viplan-blocks");
  ASSERT_FALSE(instances.empty());
  const TaskSpec& spec = instances[0].spec;
  absl::StatusOr<ReplayResult> empty = ReplayPlan(*simulator_, spec, {}, Deadline::Infinite());
  ASSERT_TRUE(empty.ok()) << empty.status();
  EXPECT_FALSE(empty->reached_goal);
  absl::StatusOr<ReplayResult> bogus =
      ReplayPlan(*simulator_, spec, {GroundAction{"fly", {"r"}}}, Deadline::Infinite());
  ASSERT_TRUE(bogus.ok());
  EXPECT_FALSE(bogus->reached_goal);
  EXPECT_THAT(bogus->failure, ::testing::HasSubstr("not an action"));
}

TEST(PlotTest, DrawsAPngAndRejectsAnEmptyChart) {
  Chart chart;
  chart.series.push_back(Series{"a", {{0, 1}, {0.5, 0.4}, {1, 0}}});
  absl::StatusOr<std::string> png = DrawChartPng(chart);
  ASSERT_TRUE(png.ok()) << png.status();
  EXPECT_EQ(png->substr(1, 3), "PNG");
  Chart empty;
  empty.log_y = true;
  empty.series.push_back(Series{"zero", {{1, 0}}});  // y <= 0 is not drawable on a log axis
  EXPECT_EQ(DrawChartPng(empty).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace symbolizer::eval
