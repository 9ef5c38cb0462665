// The CLI's pieces below the flags: ProgressPrinter's three modes on a real FILE, and
// WritePlanPictures against a real simulator service on loopback (frames per step, and the
// errors for a bad plan, a text world and bad file names).
#include <cstdio>
#include <string>
#include <vector>

#include "client/channel.h"
#include "client/cli/plan_picture.h"
#include "client/cli/progress.h"
#include "client/simulator_client.h"
#include "core/image/image_codec.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/embedded/embedded_services.h"
#include "tests/testing/test_files.h"

namespace symbolizer::cli {
namespace {

using ::testing::HasSubstr;

const std::string kData = std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/";

SearchProgress At(double seconds, int64_t expanded) {
  return SearchProgress{expanded, 2 * expanded, 3, seconds};
}

// Feeds events at the given search times to a printer and returns what it wrote.
std::string Print(ProgressPrinter::Mode mode, const std::vector<double>& times) {
  std::FILE* out = std::tmpfile();
  ProgressPrinter printer(out, mode, absl::Seconds(1));
  for (size_t i = 0; i < times.size(); ++i) printer.Update(At(times[i], static_cast<int64_t>(i)));
  printer.Finish();
  std::rewind(out);
  std::string text;
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), out)) > 0) text.append(buffer, n);
  std::fclose(out);
  return text;
}

TEST(ProgressPrinterTest, PeriodicLinesEveryIntervalEndingWithTheLastEvent) {
  EXPECT_EQ(Print(ProgressPrinter::Mode::kPeriodic, {0.25, 0.5, 1.0, 1.25, 1.5, 2.1, 2.2}),
            "progress: expanded 2, generated 4, best goal count 3, elapsed 1.00s\n"
            "progress: expanded 5, generated 10, best goal count 3, elapsed 2.10s\n"
            "progress: expanded 6, generated 12, best goal count 3, elapsed 2.20s\n");
  // Shorter than one interval: nothing at all.
  EXPECT_EQ(Print(ProgressPrinter::Mode::kPeriodic, {0.25, 0.5, 0.6}), "");
}

TEST(ProgressPrinterTest, EveryAndTerminalModes) {
  EXPECT_EQ(Print(ProgressPrinter::Mode::kEvery, {0.1, 0.2}),
            "progress: expanded 0, generated 0, best goal count 3, elapsed 0.10s\n"
            "progress: expanded 1, generated 2, best goal count 3, elapsed 0.20s\n");
  EXPECT_EQ(Print(ProgressPrinter::Mode::kTerminal, {0.1, 0.2}),
            "\rprogress: expanded 0, generated 0, best goal count 3, elapsed 0.10s\033[K"
            "\rprogress: expanded 1, generated 2, best goal count 3, elapsed 0.20s\033[K"
            "\r\033[K");
  EXPECT_EQ(Print(ProgressPrinter::Mode::kTerminal, {}), "");
}

class PlanPicturesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<std::unique_ptr<server::EmbeddedServices>> services =
        server::EmbeddedServices::Start(server::EmbeddedOptions());
    ASSERT_TRUE(services.ok()) << services.status();
    services_ = *std::move(services);
    simulator_ = std::make_unique<client::SimulatorClient>(
        client::MakeChannel(services_->simulator_address()));
    spec_ = TaskSpec{"sprite-blocks", "", ReadTestFile(kData + "blocks/problem1.pddl"), ""};
  }
  std::string Path(const std::string& name) {
    return ::testing::TempDir() + "/cli_pictures_test_" + name;
  }
  std::vector<GroundAction> Plan(const std::vector<std::string>& steps) {
    std::vector<GroundAction> plan;
    for (const std::string& s : steps) plan.push_back(*ParseGroundAction(s));
    return plan;
  }

  std::unique_ptr<server::EmbeddedServices> services_;
  std::unique_ptr<client::SimulatorClient> simulator_;
  TaskSpec spec_;
};

TEST_F(PlanPicturesTest, OneFramePerStateAlongThePlan) {
  PlanPictureOptions options;
  options.strip_path = Path("strip.png");
  options.strip_gap = 0;
  options.frame_width = 64;
  ASSERT_TRUE(CheckPlanPictureOptions(options).ok());
  // problem1's scene has a clear block the robot can pick up and put down again.
  absl::StatusOr<ResetResult> reset = simulator_->Reset(spec_, false, Deadline::Infinite());
  ASSERT_TRUE(reset.ok()) << reset.status();
  std::string pick;
  for (const GroundAction& a : reset->info.actions) {
    if (a.name == "pick-up") {
      absl::StatusOr<std::optional<State>> next = simulator_->Step(
          spec_, reset->info.initial, *reset->info.FindAction(a), Deadline::Infinite());
      if (next.ok() && next->has_value()) {
        pick = a.ToString();
        break;
      }
    }
  }
  ASSERT_FALSE(pick.empty());
  std::string put = pick;
  put.replace(put.find("pick-up"), 7, "put-down");
  absl::StatusOr<int> frames =
      WritePlanPictures(*simulator_, spec_, Plan({pick, put}), options, Deadline::Infinite());
  ASSERT_TRUE(frames.ok()) << frames.status();
  EXPECT_EQ(*frames, 3);
  absl::StatusOr<cv::Mat> strip = image::DecodeImage(ReadTestFile(options.strip_path));
  ASSERT_TRUE(strip.ok()) << strip.status();
  EXPECT_EQ(strip->cols, 3 * 64);
  // Picking up and putting down again: the first and last frames are the same scene.
  const cv::Mat first = (*strip)(cv::Rect(0, 0, 64, strip->rows));
  const cv::Mat held = (*strip)(cv::Rect(64, 0, 64, strip->rows));
  const cv::Mat last = (*strip)(cv::Rect(128, 0, 64, strip->rows));
  EXPECT_EQ(cv::norm(first, last, cv::NORM_L1), 0);
  EXPECT_GT(cv::norm(first, held, cv::NORM_L1), 0);

  // An empty plan is the initial state alone.
  options.strip_path.clear();
  options.gif_path = Path("empty.gif");
  frames = WritePlanPictures(*simulator_, spec_, {}, options, Deadline::Infinite());
  ASSERT_TRUE(frames.ok()) << frames.status();
  EXPECT_EQ(*frames, 1);
  EXPECT_EQ(ReadTestFile(options.gif_path).substr(0, 6), "GIF89a");
}

TEST_F(PlanPicturesTest, BadPlansWorldsAndNamesAreInvalidArguments) {
  PlanPictureOptions options;
  options.gif_path = Path("bad.gif");
  absl::StatusOr<int> unknown =
      WritePlanPictures(*simulator_, spec_, Plan({"(fly a)"}), options, Deadline::Infinite());
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(unknown.status().message(), HasSubstr("plan step 1"));
  // Two pick-ups in a row: the second cannot apply (the hand is full).
  absl::StatusOr<ResetResult> reset = simulator_->Reset(spec_, false, Deadline::Infinite());
  ASSERT_TRUE(reset.ok());
  std::vector<GroundAction> picks;
  for (const GroundAction& a : reset->info.actions) {
    if (a.name == "pick-up") picks.push_back(a);
  }
  ASSERT_FALSE(picks.empty());
  std::vector<GroundAction> twice;
  for (const GroundAction& a : picks) {
    absl::StatusOr<std::optional<State>> next = simulator_->Step(
        spec_, reset->info.initial, *reset->info.FindAction(a), Deadline::Infinite());
    if (next.ok() && next->has_value()) twice = {a, a};
  }
  ASSERT_EQ(twice.size(), 2u);
  absl::StatusOr<int> inapplicable =
      WritePlanPictures(*simulator_, spec_, twice, options, Deadline::Infinite());
  EXPECT_EQ(inapplicable.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(inapplicable.status().message(), HasSubstr("plan step 2"));

  const TaskSpec text{"pddl", ReadTestFile(kData + "blocks.pddl"),
                      ReadTestFile(kData + "blocks/problem1.pddl"), ""};
  absl::StatusOr<int> text_world =
      WritePlanPictures(*simulator_, text, {}, options, Deadline::Infinite());
  EXPECT_EQ(text_world.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(text_world.status().message(), HasSubstr("renders text"));

  PlanPictureOptions names;
  names.strip_path = "plan.gif";
  EXPECT_EQ(CheckPlanPictureOptions(names).code(), absl::StatusCode::kInvalidArgument);
  names.strip_path = "plan.PNG";
  names.gif_path = "plan.png";
  EXPECT_EQ(CheckPlanPictureOptions(names).code(), absl::StatusCode::kInvalidArgument);
  names.gif_path = "Plan.GIF";
  EXPECT_TRUE(CheckPlanPictureOptions(names).ok());
  names.gif_delay_ms = -1;
  EXPECT_EQ(CheckPlanPictureOptions(names).code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace symbolizer::cli
