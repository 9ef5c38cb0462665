// `symbolizer render` logic on real files: initial image, a plan's per-step images and strip,
// JPEG output, text worlds, and the errors a user sees for bad plans.
#include "client/cli/render_command.h"

#include <filesystem>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/image/image_codec.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/sprite/sprite_worlds.h"
#include "tests/sim/world_test_util.h"
#include "tests/testing/test_files.h"

namespace symbolizer::cli {
namespace {

using sim::testing_util::SharedPath;

class RenderCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sim::RegisterBuiltinWorlds(registry_);
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  std::string Path(const std::string& name) { return (dir_ / name).string(); }
  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(Path(name)) << text;
    return Path(name);
  }
  sim::WorldRegistry registry_;
  std::filesystem::path dir_;
};

TEST_F(RenderCommandTest, InitialStateImage) {
  RenderRequest r;
  r.world = "sprite-blocks";
  r.problem_path = SharedPath("data/pddlgym/blocks/problem1.pddl");
  r.out_path = Path("init.png");
  auto written = RunRender(registry_, r);
  ASSERT_TRUE(written.ok()) << written.status();
  EXPECT_THAT(*written, testing::ElementsAre(r.out_path));
  auto image = image::DecodeImage(ReadTestFile(r.out_path));
  ASSERT_TRUE(image.ok());
  EXPECT_EQ(image->size(), cv::Size(480, 480));
  r.out_path = Path("init.jpg");
  r.width = 240;
  ASSERT_TRUE(RunRender(registry_, r).ok());
  const std::string jpeg = ReadTestFile(r.out_path);
  EXPECT_EQ(jpeg.substr(0, 2), std::string("\xff\xd8", 2));
  EXPECT_EQ(image::DecodeImage(jpeg)->size(), cv::Size(240, 240));
}

TEST_F(RenderCommandTest, PlanGivesOneImagePerStepAndAStrip) {
  RenderRequest r;
  r.world = "viplan-blocks";
  r.problem_path = SharedPath("data/viplan/blocksworld/problems/simple/simple_problem_3.pddl");
  // The reference plan from metadata.json, in the CLI's accepted spellings.
  r.plan_path =
      Write("plan.txt", "; reference plan\n(moveblock o c2)\nmoveblock(r, c4)\n\nmoveblock y c1\n");
  r.out_path = Path("run.png");
  auto written = RunRender(registry_, r);
  ASSERT_TRUE(written.ok()) << written.status();
  ASSERT_EQ(written->size(), 5u);
  EXPECT_EQ((*written)[0], Path("run_step000.png"));
  EXPECT_EQ((*written)[3], Path("run_step003.png"));
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(image::DecodeImage(ReadTestFile((*written)[i]))->size(), cv::Size(600, 400));
  }
  EXPECT_NE(ReadTestFile((*written)[0]), ReadTestFile((*written)[1]));
  auto strip = image::DecodeImage(ReadTestFile(r.out_path));
  ASSERT_TRUE(strip.ok());
  EXPECT_EQ(strip->cols, 4 * 600 + 5 * 8);
  EXPECT_EQ(strip->rows, 400 + 2 * 8);
}

TEST_F(RenderCommandTest, BadPlansNameTheStep) {
  RenderRequest r;
  r.world = "sprite-hanoi";
  r.problem_path = SharedPath("data/pddlgym/hanoi/problem1.pddl");
  r.out_path = Path("h.png");
  r.plan_path = Write("bad.txt", "(move d1 d2 peg2)\n(move d2 d3 peg2)\n");
  auto status = RunRender(registry_, r).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), testing::HasSubstr("step 2"));
  EXPECT_THAT(status.message(), testing::HasSubstr("not applicable"));
  r.plan_path = Write("unknown.txt", "(fly d1)\n");
  EXPECT_THAT(RunRender(registry_, r).status().message(), testing::HasSubstr("not an action"));
  r.plan_path = Write("syntax.txt", "(move d1 peg2)\n(move d1 & peg3)\n");
  EXPECT_THAT(RunRender(registry_, r).status().message(), testing::HasSubstr("syntax.txt:2"));
  r.plan_path = Path("missing.txt");
  EXPECT_EQ(RunRender(registry_, r).status().code(), absl::StatusCode::kNotFound);
  r.plan_path.clear();
  r.out_path = Path("h.gif");
  EXPECT_EQ(RunRender(registry_, r).status().code(), absl::StatusCode::kInvalidArgument);
  r.world = "no-such-world";
  EXPECT_EQ(RunRender(registry_, r).status().code(), absl::StatusCode::kNotFound);
}

TEST_F(RenderCommandTest, HanoiAndBlocksPlans) {
  RenderRequest r;
  r.world = "sprite-hanoi-color";
  r.problem_path =
      Write("colors.pddl", sim::SpriteWorldExamples(sim::SpriteKind::kHanoiColor)[0].problem_pddl);
  r.plan_path = Write("hanoi.txt", "(move blue green right)\n(move green red middle)\n");
  r.out_path = Path("hanoi.png");
  auto written = RunRender(registry_, r);
  ASSERT_TRUE(written.ok()) << written.status();
  EXPECT_EQ(image::DecodeImage(ReadTestFile(r.out_path))->rows, 225 + 16);
  r.world = "sprite-blocks";
  r.problem_path = SharedPath("data/pddlgym/blocks/problem3.pddl");
  r.plan_path = Write("blocks.txt", "");
  r.out_path = Path("blocks.png");
  ASSERT_TRUE(RunRender(registry_, r).ok());  // an empty plan renders the initial state only
  EXPECT_EQ(image::DecodeImage(ReadTestFile(r.out_path))->size(), cv::Size(480, 480));
}

TEST_F(RenderCommandTest, TextWorldWritesDescriptions) {
  RenderRequest r;
  r.world = "viplan-household";
  r.problem_path = SharedPath("data/viplan/household/simple/locking_every_door_simple.pddl");
  r.out_path = Path("doors.txt");
  r.plan_path = Write("plan.txt", "(navigate-to door_1)\n(close-container door_1)\n");
  auto written = RunRender(registry_, r);
  if (!written.ok()) {
    // The scene generator may have started the agent at door_1 already.
    r.plan_path = Write("plan.txt", "(close-container door_1)\n");
    written = RunRender(registry_, r);
  }
  ASSERT_TRUE(written.ok()) << written.status();
  const std::string text = ReadTestFile(r.out_path);
  EXPECT_THAT(text, testing::HasSubstr("door_1 is open."));
  EXPECT_THAT(text, testing::HasSubstr("door_1 is closed."));
}

}  // namespace
}  // namespace symbolizer::cli
