// Image utilities and the PDDLGym-style renderers, checked on real pixels and real encodings.
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/task/atom.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/render/canvas.h"
#include "sim/render/colors.h"
#include "sim/render/strip.h"
#include "sim/sprite/sprite_renderers.h"

namespace symbolizer::sim {
namespace {

using render::Rgb;

std::vector<Atom> Atoms(const std::vector<std::string>& texts) {
  std::vector<Atom> out;
  for (const std::string& t : texts) out.push_back(*ParseAtom(t));
  return out;
}

cv::Vec3b At(const cv::Mat& m, int x, int y) { return m.at<cv::Vec3b>(y, x); }
cv::Vec3b Bgr(const cv::Scalar& s) {
  return cv::Vec3b(static_cast<uchar>(s[0]), static_cast<uchar>(s[1]), static_cast<uchar>(s[2]));
}

TEST(ImageTest, OneRowStripScalesToTallest) {
  std::vector<cv::Mat> frames{cv::Mat(100, 50, CV_8UC3, cv::Scalar(0, 0, 255)),
                              cv::Mat(50, 50, CV_8UC3, cv::Scalar(0, 255, 0))};
  render::StripOptions options;
  options.gap = 4;
  cv::Mat strip = render::FrameStrip(frames, options);
  EXPECT_EQ(strip.rows, 100 + 8);
  EXPECT_EQ(strip.cols, 4 + 50 + 4 + 100 + 4);
  EXPECT_EQ(At(strip, 4 + 25, 50), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(At(strip, 4 + 50 + 4 + 50, 50), cv::Vec3b(0, 255, 0));
  EXPECT_EQ(At(strip, 1, 1), cv::Vec3b(255, 255, 255));
  EXPECT_TRUE(render::FrameStrip({}).empty());
}

TEST(ColorsTest, NamesAndPalettes) {
  EXPECT_EQ(*render::NamedColor("Red"), Rgb(255, 0, 0));
  EXPECT_EQ(*render::ColorInName("green_disk1"), Rgb(0, 128, 0));
  EXPECT_EQ(*render::ColorInName("grey"), Rgb(128, 128, 128));
  EXPECT_FALSE(render::ColorInName("a").has_value());
  EXPECT_FALSE(render::ColorInName("d1").has_value());
  const auto palette = render::PddlgymBlockPalette(30);
  ASSERT_EQ(palette.size(), 30u);
  EXPECT_EQ(palette[0], Rgb(230, 26, 26));
  EXPECT_EQ(palette[11], Rgb(16, 155, 122));
  for (size_t i = 0; i < palette.size(); ++i) {
    for (size_t j = i + 1; j < palette.size(); ++j)
      EXPECT_NE(palette[i], palette[j]) << i << " " << j;
  }
}

TEST(CanvasTest, MapsUnitsWithEqualAspectCentred) {
  render::UnitCanvas c(630, 225, -0.05, 4.25, -0.05, 1.55);
  EXPECT_NEAR(c.scale(), 140.625, 1e-9);
  EXPECT_NEAR(c.ToPixel(-0.05, -0.05).x, (630 - 4.3 * 140.625) / 2, 1e-9);
  EXPECT_NEAR(c.ToPixel(0, 1.55).y, 0, 1e-9);
}

TEST(SpriteRendererTest, BlocksFollowPddlgymLayout) {
  Vocabulary vocabulary;
  vocabulary.types = {TypeDef{"block", {}}, TypeDef{"robot", {}}};
  std::vector<Object> objects{
      {"d", "block"}, {"b", "block"}, {"a", "block"}, {"c", "block"}, {"robot", "robot"}};
  auto init = Atoms({"(on a b)", "(on b c)", "(ontable c)", "(holding d)", "(clear a)"});
  sprite::BlocksStyle style = sprite::MakeBlocksStyle(vocabulary, objects, init);
  ASSERT_THAT(style.blocks, testing::ElementsAre("a", "b", "c", "d"));
  EXPECT_EQ(style.colors[0], Rgb(230, 26, 26));
  EXPECT_EQ(style.colors[1], Rgb(112, 227, 246));
  cv::Mat image = sprite::RenderBlocks(style, init, cv::Size(480, 480));
  ASSERT_EQ(image.size(), cv::Size(480, 480));
  // Scale 480/3.3 px per unit; pixel of unit point (x, y) = ((x+.05)s, 480-(y+.05)s).
  const double s = 480 / 3.3;
  auto px = [&](double x, double y) {
    return At(image, int((x + 0.05) * s), int(480 - (y + 0.05) * s));
  };
  EXPECT_EQ(px(1.6, 0.2), Bgr(Rgb(128, 51, 0)));  // table
  // The pile c, b, a stands in c's slot (index 2): x from 0.08 + 2 * 0.8, blocks 0.44 tall.
  EXPECT_EQ(px(2.0, 0.48 + 0.22), Bgr(style.colors[2]));  // c at the bottom
  EXPECT_EQ(px(2.0, 0.48 + 0.44 + 0.22), Bgr(style.colors[1]));
  EXPECT_EQ(px(2.0, 0.48 + 0.88 + 0.22), Bgr(style.colors[0]));
  EXPECT_EQ(px(0.4, 0.7), cv::Vec3b(255, 255, 255));  // a's slot is empty
  EXPECT_EQ(px(1.2, 3.05), Bgr(Rgb(102, 102, 102)));  // robot bar beside the held block
  EXPECT_EQ(px(1.6, 2.9), Bgr(style.colors[3]));      // d held, overlapping the bar
  EXPECT_EQ(px(1.6, 2.6), cv::Vec3b(255, 255, 255));

  cv::Mat big = sprite::RenderBlocks(style, init, cv::Size(960, 960));
  EXPECT_EQ(big.size(), cv::Size(960, 960));
  EXPECT_EQ(sprite::ResolveSize(960, 0, cv::Size(480, 480)), cv::Size(960, 960));
  EXPECT_EQ(sprite::ResolveSize(0, 450, cv::Size(630, 225)), cv::Size(1260, 450));
}

TEST(SpriteRendererTest, BlocksNamedByColourUseThatColour) {
  Vocabulary vocabulary;
  std::vector<Object> objects{{"red"}, {"blue"}, {"x"}};
  auto init = Atoms({"(ontable red)", "(on blue red)", "(ontable x)", "(handempty)"});
  sprite::BlocksStyle style = sprite::MakeBlocksStyle(vocabulary, objects, init);
  ASSERT_THAT(style.blocks, testing::ElementsAre("blue", "red", "x"));
  EXPECT_EQ(style.colors[0], Rgb(0, 0, 255));
  EXPECT_EQ(style.colors[1], Rgb(255, 0, 0));
  EXPECT_EQ(style.colors[2], Rgb(230, 26, 26));  // the first palette colour
  // Many blocks still render (PDDLGym's own sizes would be negative from 15 blocks on).
  std::vector<Object> many;
  std::vector<Atom> table;
  for (int i = 0; i < 30; ++i) {
    many.push_back({absl::StrCat("b", i)});
    table.push_back(*ParseAtom(absl::StrCat("(ontable b", i, ")")));
  }
  cv::Mat image = sprite::RenderBlocks(sprite::MakeBlocksStyle(vocabulary, many, table), table,
                                       cv::Size(480, 480));
  const double s = 480 / 3.3;
  EXPECT_NE(At(image, int((0.08 + 0.02 + 0.05) * s), int(480 - (0.48 + 0.02 + 0.05) * s)),
            cv::Vec3b(255, 255, 255));
}

TEST(SpriteRendererTest, HanoiDiscWidthsBySize) {
  std::vector<Object> objects{{"peg1"}, {"peg2"}, {"peg3"}, {"d1"}, {"d2"}, {"d3"}};
  auto init =
      Atoms({"(smaller peg1 d1)", "(smaller peg1 d2)", "(smaller peg1 d3)", "(smaller peg2 d1)",
             "(smaller peg2 d2)", "(smaller peg2 d3)", "(smaller peg3 d1)", "(smaller peg3 d2)",
             "(smaller peg3 d3)", "(smaller d2 d1)", "(smaller d3 d1)", "(smaller d3 d2)",
             "(on d3 peg1)", "(on d2 d3)", "(on d1 peg3)"});
  sprite::HanoiStyle style = sprite::MakeHanoiStyle(objects, init, false);
  ASSERT_THAT(style.pegs, testing::ElementsAre("peg1", "peg2", "peg3"));
  ASSERT_THAT(style.discs, testing::ElementsAre("d3", "d2", "d1"));
  cv::Mat image = sprite::RenderHanoi(style, init, cv::Size(630, 225));
  ASSERT_EQ(image.size(), cv::Size(630, 225));
  const double s = 140.625, off = (630 - 4.3 * s) / 2;
  auto px = [&](double x, double y) {
    return At(image, int(off + (x + 0.05) * s), int(225 - (y + 0.05) * s));
  };
  const cv::Vec3b red = Bgr(Rgb(204, 26, 26)), white(255, 255, 255), grey = Bgr(Rgb(128, 128, 128));
  // d3 (largest, 0.98 wide) at the bottom of peg1 (centre 0.7); d2 (0.98 - 0.327) above it.
  EXPECT_EQ(px(0.7 - 0.45, 0.15), red);
  EXPECT_EQ(px(0.7 - 0.45, 0.45), white);
  EXPECT_EQ(px(0.7 - 0.30, 0.45), red);
  // d1, the smallest (0.327 wide), alone on peg3 (centre 3.5).
  EXPECT_EQ(px(3.5 - 0.14, 0.15), red);
  EXPECT_EQ(px(3.5 - 0.20, 0.15), white);
  EXPECT_EQ(px(2.1, 0.6), grey);  // the empty middle peg
  EXPECT_EQ(px(2.1 + 0.1, 0.6), white);

  sprite::HanoiStyle colored = sprite::MakeHanoiStyle(
      {{"left"}, {"middle"}, {"right"}, {"red"}, {"green"}, {"blue"}},
      Atoms({"(smaller left red)", "(smaller left green)", "(smaller left blue)",
             "(smaller blue green)", "(smaller blue red)", "(smaller green red)"}),
      true);
  ASSERT_THAT(colored.pegs, testing::ElementsAre("left", "middle", "right"));
  ASSERT_THAT(colored.discs, testing::ElementsAre("blue", "green", "red"));
  EXPECT_EQ(colored.colors[0], Rgb(0, 0, 255));
  EXPECT_EQ(colored.colors[2], Rgb(255, 0, 0));
}

}  // namespace
}  // namespace symbolizer::sim
