// The sprite and ViPlan worlds on real data: PDDLGym's train problems and ViPlan's simple
// splits compile, are solvable through the worlds' successor function, render recognisable
// images (pixels checked where the layout puts each object) and reject specs they cannot draw.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/image/image_codec.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/sprite/pddlgym_problems.h"
#include "sim/sprite/sprite_worlds.h"
#include "sim/viplan/household.h"
#include "sim/viplan/viplan_worlds.h"
#include "tests/sim/world_test_util.h"
#include "tests/testing/test_files.h"

namespace symbolizer::sim {
namespace {

using testing_util::BfsPlan;
using testing_util::SharedPath;

std::vector<std::string> PddlFiles(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(SharedPath(dir))) {
    if (e.path().extension() == ".pddl") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::shared_ptr<const WorldTask> MustCompile(const World& world, const TaskSpec& spec) {
  auto task = world.Compile(spec);
  EXPECT_TRUE(task.ok()) << task.status();
  return task.ok() ? *task : nullptr;
}

// The state after applying `plan` (action strings) from the initial state.
State RunPlan(const WorldTask& task, const std::vector<std::string>& plan) {
  State s = task.info().initial;
  for (const std::string& text : plan) {
    auto action = ParseGroundAction(text);
    EXPECT_TRUE(action.ok()) << text;
    auto id = task.info().FindAction(*action);
    EXPECT_TRUE(id.has_value()) << text;
    if (!id) return s;
    auto next = task.Step(s.view(), *id);
    EXPECT_TRUE(next.ok() && next->has_value()) << text << " not applicable";
    if (!next.ok() || !next->has_value()) return s;
    s = **next;
  }
  return s;
}

cv::Mat Image(const WorldTask& task, const State& s, RenderOptions options = {}) {
  auto obs = task.Render(s.view(), options);
  EXPECT_TRUE(obs.ok()) << obs.status();
  if (!obs.ok()) return cv::Mat();
  EXPECT_TRUE(obs->truth.has_value());
  auto image = image::DecodeImage(obs->image);
  EXPECT_TRUE(image.ok());
  return image.ok() ? *image : cv::Mat();
}

TEST(SpriteWorldsTest, PddlgymTrainProblemsSolveWithBuiltinAndGivenDomain) {
  SpriteWorld world(SpriteKind::kBlocks);
  const std::string domain = ReadTestFile(SharedPath("data/pddlgym/blocks.pddl"));
  for (const std::string& file : PddlFiles("data/pddlgym/blocks")) {
    for (const std::string& d : {std::string(), domain}) {
      auto task = MustCompile(world, TaskSpec{"sprite-blocks", d, ReadTestFile(file), ""});
      ASSERT_NE(task, nullptr) << file;
      auto plan = BfsPlan(*task);
      ASSERT_TRUE(plan.has_value()) << file;
      EXPECT_GT(plan->size(), 0u);
    }
  }
  // The operator-actions variant (0-ary handempty, no robot) draws and plans too.
  const std::string ops = ReadTestFile(SharedPath("data/pddlgym/blocks_operator_actions.pddl"));
  for (const std::string& file : PddlFiles("data/pddlgym/blocks_operator_actions")) {
    auto task = MustCompile(world, TaskSpec{"sprite-blocks", ops, ReadTestFile(file), ""});
    ASSERT_NE(task, nullptr);
    EXPECT_TRUE(BfsPlan(*task).has_value()) << file;
    EXPECT_EQ(Image(*task, task->info().initial).size(), cv::Size(480, 480));
  }
  SpriteWorld hanoi(SpriteKind::kHanoi);
  for (const std::string& file : PddlFiles("data/pddlgym/hanoi")) {
    auto task = MustCompile(hanoi, TaskSpec{"sprite-hanoi", "", ReadTestFile(file), ""});
    ASSERT_NE(task, nullptr);
    auto plan = BfsPlan(*task);
    ASSERT_TRUE(plan.has_value()) << file;
  }
}

TEST(SpriteWorldsTest, ExamplesAreSolvableAndRender) {
  for (SpriteKind kind : {SpriteKind::kBlocks, SpriteKind::kHanoi, SpriteKind::kHanoiColor}) {
    SpriteWorld world(kind);
    for (const TaskSpec& spec : SpriteWorldExamples(kind)) {
      auto task = MustCompile(world, spec);
      ASSERT_NE(task, nullptr);
      auto plan = BfsPlan(*task);
      ASSERT_TRUE(plan.has_value()) << spec.problem_pddl;
      const cv::Size expected =
          kind == SpriteKind::kBlocks ? cv::Size(480, 480) : cv::Size(630, 225);
      EXPECT_EQ(Image(*task, task->info().initial).size(), expected);
    }
  }
  // 3 discs need 7 moves.
  SpriteWorld hanoi(SpriteKind::kHanoi);
  auto task = MustCompile(hanoi, SpriteWorldExamples(SpriteKind::kHanoi)[0]);
  EXPECT_EQ(BfsPlan(*task)->size(), 7u);
}

TEST(SpriteWorldsTest, BlocksImageShowsThePlanOutcome) {
  SpriteWorld world(SpriteKind::kBlocks);
  std::string problem = R"((define (problem t) (:domain blocks)
      (:objects red green blue - block robot - robot)
      (:init (ontable red) (ontable green) (ontable blue) (clear red) (clear green) (clear blue)
             (handempty robot) (pickup red) (pickup green) (pickup blue) (putdown red)
             (stack red green) (stack green blue))
      (:goal (and (on red green) (on green blue)))))";
  auto task = MustCompile(world, TaskSpec{"sprite-blocks", "", problem, ""});
  ASSERT_NE(task, nullptr);
  State s = task->info().initial;
  auto step = [&](const std::string& text) {
    auto id = task->info().FindAction(*ParseGroundAction(text));
    ASSERT_TRUE(id.has_value()) << text;
    auto next = task->Step(s.view(), *id);
    ASSERT_TRUE(next.ok() && next->has_value()) << text;
    s = **next;
  };
  step("(pick-up green robot)");
  step("(stack green blue robot)");
  step("(pick-up red robot)");
  cv::Mat holding = Image(*task, s);
  step("(stack red green robot)");
  cv::Mat image = Image(*task, s);
  ASSERT_EQ(image.size(), cv::Size(480, 480));
  // Slots: blue 0, green 1, red 2 (3 blocks: slot 1.0667 wide, blocks 0.64 tall).
  const double sc = 480 / 3.3;
  auto px = [&](const cv::Mat& m, double x, double y) {
    return m.at<cv::Vec3b>(int(480 - (y + 0.05) * sc), int((x + 0.05) * sc));
  };
  const cv::Vec3b blue(255, 0, 0), green(0, 128, 0), red(0, 0, 255), white(255, 255, 255);
  EXPECT_EQ(px(image, 0.5, 0.48 + 0.32), blue);
  EXPECT_EQ(px(image, 0.5, 0.48 + 0.64 + 0.32), green);
  EXPECT_EQ(px(image, 0.5, 0.48 + 1.28 + 0.32), red);
  EXPECT_EQ(px(image, 1.6, 0.8), white);
  EXPECT_EQ(px(image, 2.7, 0.8), white);
  EXPECT_EQ(px(holding, 1.6, 2.88 - 0.64 / 3 + 0.3), red);  // under the robot bar
  EXPECT_EQ(px(holding, 0.5, 0.48 + 1.28 + 0.32), white);
}

TEST(SpriteWorldsTest, RenderOptionsAndRejections) {
  SpriteWorld world(SpriteKind::kHanoiColor);
  auto task = MustCompile(world, SpriteWorldExamples(SpriteKind::kHanoiColor)[0]);
  ASSERT_NE(task, nullptr);
  const State& s = task->info().initial;
  auto jpeg = task->Render(s.view(), RenderOptions{1260, 0, "jpeg"});
  ASSERT_TRUE(jpeg.ok());
  EXPECT_EQ(jpeg->mime_type, "image/jpeg");
  EXPECT_EQ(image::DecodeImage(jpeg->image)->size(), cv::Size(1260, 450));
  auto png = task->Render(s.view(), RenderOptions{});
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png->mime_type, "image/png");
  EXPECT_THAT(png->truth->atoms, testing::Contains(*ParseAtom("(on blue green)")));
  EXPECT_EQ(task->Render(s.view(), RenderOptions{0, 0, "bmp"}).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(task->Render(s.view(), RenderOptions{-1, 0, "png"}).status().code(),
            absl::StatusCode::kInvalidArgument);
  State bad = s;
  bad.bits.push_back(0);
  EXPECT_EQ(task->Render(bad.view(), {}).status().code(), absl::StatusCode::kInvalidArgument);
  // Discs coloured by name: the bottom (red, largest) disc on the left peg.
  cv::Mat image = *image::DecodeImage(png->image);
  const double sc = 140.625, off = (630 - 4.3 * sc) / 2;
  EXPECT_EQ(image.at<cv::Vec3b>(int(225 - (0.15 + 0.05) * sc), int(off + (0.7 - 0.4 + 0.05) * sc)),
            cv::Vec3b(0, 0, 255));

  // A hanoi domain cannot be drawn as blocks; a malformed problem is INVALID_ARGUMENT.
  SpriteWorld blocks(SpriteKind::kBlocks);
  auto wrong =
      blocks.Compile(TaskSpec{"sprite-blocks", std::string(sprite::PddlgymHanoiDomain()),
                              SpriteWorldExamples(SpriteKind::kHanoi)[0].problem_pddl, ""});
  EXPECT_EQ(wrong.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(wrong.status().message(), testing::HasSubstr("ontable"));
  EXPECT_EQ(blocks.Compile(TaskSpec{"sprite-blocks", "", "(define (problem", ""}).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(ViplanWorldsTest, SimpleSplitSolvableWithOptimalLengthsAndReferencePlansValid) {
  ViplanBlocksWorld world;
  const nlohmann::json metadata = nlohmann::json::parse(
      ReadTestFile(SharedPath("data/viplan/blocksworld/problems/simple/metadata.json")), nullptr,
      false);
  ASSERT_FALSE(metadata.is_discarded());
  int files = 0;
  for (const std::string& file : PddlFiles("data/viplan/blocksworld/problems/simple")) {
    ++files;
    auto task = MustCompile(world, TaskSpec{"viplan-blocks", "", ReadTestFile(file), ""});
    ASSERT_NE(task, nullptr);
    auto plan = BfsPlan(*task);
    ASSERT_TRUE(plan.has_value()) << file;
    EXPECT_GE(plan->size(), 3u) << file;
    EXPECT_LE(plan->size(), 5u) << file;
    const std::string name = std::filesystem::path(file).stem().string();
    ASSERT_TRUE(metadata.contains(name));
    std::vector<std::string> reference;
    for (const auto& a : metadata[name]["reference_plan"])
      reference.push_back(a.get<std::string>());
    EXPECT_TRUE(task->info().IsGoal(RunPlan(*task, reference).view())) << name;
    EXPECT_GE(reference.size(), plan->size());
  }
  EXPECT_EQ(files, 25);
  EXPECT_EQ(ViplanBlocksExamples().size(), 25u);
}

TEST(ViplanWorldsTest, ColumnsImageShowsBlocksInTheirColumns) {
  ViplanBlocksWorld world;
  auto task = MustCompile(
      world,
      TaskSpec{
          "viplan-blocks", "",
          ReadTestFile(SharedPath("data/viplan/blocksworld/problems/simple/simple_problem_3.pddl")),
          ""});
  ASSERT_NE(task, nullptr);
  cv::Mat image = Image(*task, task->info().initial);
  ASSERT_EQ(image.size(), cv::Size(600, 400));
  // Count pure block-colour pixels per column quarter: O in C4, Y and R stacked in C3.
  auto count = [&](int column, cv::Vec3b color) {
    int n = 0;
    for (int y = 0; y < image.rows; ++y) {
      for (int x = column * 150; x < (column + 1) * 150; ++x)
        n += image.at<cv::Vec3b>(y, x) == color;
    }
    return n;
  };
  const cv::Vec3b orange(0, 128, 255), yellow(0, 255, 255), red(0, 0, 255);
  EXPECT_GT(count(3, orange), 1000);
  EXPECT_GT(count(2, yellow), 1000);
  EXPECT_GT(count(2, red), 1000);
  EXPECT_EQ(count(0, red) + count(1, red) + count(3, red), 0);
  // After moving O to C1 it is in the first quarter.
  State s = RunPlan(*task, {"(moveblock o c1)"});
  image = Image(*task, s);
  EXPECT_GT(count(0, orange), 1000);
  EXPECT_EQ(count(3, orange), 0);
}

TEST(ViplanWorldsTest, HouseholdSimpleTasksSolvableWithTextObservations) {
  ViplanHouseholdWorld world;
  ASSERT_EQ(ViplanHouseholdExamples().size(), 5u);
  for (const TaskSpec& spec : ViplanHouseholdExamples()) {
    // A seed above 2^53 is accepted as the exact integer it is (options keep int64).
    for (const char* options : {"", "{\"seed\": 7}", "{\"seed\": 9007199254740993}"}) {
      TaskSpec s = spec;
      s.options_json = options;
      auto task = MustCompile(world, s);
      ASSERT_NE(task, nullptr);
      auto plan = BfsPlan(*task);
      ASSERT_TRUE(plan.has_value()) << spec.problem_pddl;
      EXPECT_GT(plan->size(), 0u);
      auto obs = task->Render(task->info().initial.view(), {});
      ASSERT_TRUE(obs.ok());
      EXPECT_FALSE(obs->has_image());
      EXPECT_TRUE(obs->mime_type.empty());
      EXPECT_THAT(obs->text, testing::HasSubstr("Objects: "));
    }
  }
  // cleaning_out_drawers: the bowl is in the closed cabinet; the sink is the only furniture.
  TaskSpec drawers = ViplanHouseholdExamples()[0];
  ASSERT_THAT(drawers.problem_pddl, testing::HasSubstr("cleaning_out_drawers"));
  auto task = MustCompile(world, drawers);
  auto obs = task->Render(task->info().initial.view(), {});
  EXPECT_THAT(obs->text, testing::HasSubstr("cabinet_1 is closed."));
  EXPECT_THAT(obs->text, testing::HasSubstr("bowl_1 is inside cabinet_1."));
  EXPECT_THAT(obs->text, testing::HasSubstr("Your hand is empty."));
  EXPECT_THAT(obs->text, testing::Not(testing::HasSubstr("Within reach: bowl_1")));
  EXPECT_EQ(world.Compile(TaskSpec{"viplan-household", "", drawers.problem_pddl, "{\"colour\": 1}"})
                .status()
                .code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(
      world.Compile(TaskSpec{"viplan-household", "", drawers.problem_pddl, "{"}).status().code(),
      absl::StatusCode::kInvalidArgument);
}

TEST(ViplanWorldsTest, SceneGeneratorFollowsItsRules) {
  auto domain =
      pddl::ParseDomain(ReadTestFile(SharedPath("data/viplan/household/domain.pddl")), "domain");
  ASSERT_TRUE(domain.ok()) << domain.status();
  const std::string text = R"((define (problem p) (:domain igibson)
      (:objects apple_1 knife_1 - movable table_1 counter_1 - object fridge_1 - container)
      (:init (inside knife_1 fridge_1))
      (:goal (and (ontop apple_1 table_1)))))";
  std::set<std::string> starts;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    auto problem = pddl::ParseProblem(text, *domain, "problem");
    ASSERT_TRUE(problem.ok()) << problem.status();
    viplan::CompleteHouseholdInit(*domain, seed, *problem);
    auto again = pddl::ParseProblem(text, *domain, "problem");
    viplan::CompleteHouseholdInit(*domain, seed, *again);
    EXPECT_EQ(problem->init, again->init);  // deterministic per seed
    const std::set<Atom> init(problem->init.begin(), problem->init.end());
    // The apple lands on the counter (table_1 would satisfy the goal); the knife stays inside.
    EXPECT_TRUE(init.count(*ParseAtom("(ontop apple_1 counter_1)")));
    EXPECT_FALSE(init.count(*ParseAtom("(ontop apple_1 table_1)")));
    EXPECT_FALSE(init.count(*ParseAtom("(ontop knife_1 table_1)")) ||
                 init.count(*ParseAtom("(ontop knife_1 counter_1)")));
    int reachable = 0;
    for (const Atom& a : problem->init) {
      if (a.predicate == "reachable") {
        ++reachable;
        EXPECT_NE(a.args[0], "knife_1");  // hidden in the closed fridge
        starts.insert(a.args[0]);
      }
    }
    EXPECT_EQ(reachable, 1);
  }
  EXPECT_GT(starts.size(), 1u);  // the seed matters
}

}  // namespace
}  // namespace symbolizer::sim
