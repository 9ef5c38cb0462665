// The software rasterizer: visibility, shading, camera, supersampling and encoding.
#include "sim/render3d/render3d.h"

#include <set>

#include "core/image/image_codec.h"
#include "gtest/gtest.h"

namespace symbolizer::sim::render3d {
namespace {

Camera TopDown() {
  Camera c;
  c.eye = {0, -0.001f, 1.0f};
  c.target = {0, 0, 0};
  c.up = {0, 1, 0};
  c.fov_y_deg = 40;
  return c;
}

TEST(Render3dTest, DrawsObjectsInFrontWithTheirColour) {
  Mesh box = MakeBox({0.05f, 0.05f, 0.05f});
  Mesh table = MakeBox({0.5f, 0.5f, 0.01f});
  std::vector<Instance> scene = {
      {&table, {{0, 0, -0.01f}, {0, 0, 0, 1}}, {120, 120, 120}},
      {&box, {{0, 0, 0.05f}, {0, 0, 0, 1}}, {255, 0, 0}},
  };
  RenderSettings rs;
  rs.width = 200;
  rs.height = 100;
  absl::StatusOr<Image> img = Render(scene, TopDown(), rs);
  ASSERT_TRUE(img.ok()) << img.status();
  EXPECT_EQ(img->width, 200);
  EXPECT_EQ(img->height, 100);
  Rgb centre = img->At(100, 50);
  EXPECT_GT(centre.r, 100);  // the red box is nearer than the table
  EXPECT_EQ(centre.g, 0);
  Rgb side = img->At(100 + 30, 50);  // table only
  EXPECT_EQ(side.r, side.g);
  EXPECT_GT(side.r, 30);
  Rgb corner = img->At(0, 0);  // beyond the table: background
  EXPECT_EQ(corner, rs.background);
}

TEST(Render3dTest, LambertShadingDependsOnTheFace) {
  Mesh box = MakeBox({0.1f, 0.1f, 0.1f});
  std::vector<Instance> scene = {{&box, {{0, 0, 0}, YawQuaternion(0.6f)}, {200, 200, 200}}};
  Camera cam;
  cam.eye = {0.6f, -0.8f, 0.6f};
  RenderSettings rs;
  rs.width = rs.height = 160;
  absl::StatusOr<Image> img = Render(scene, cam, rs);
  ASSERT_TRUE(img.ok());
  // Collect the distinct non-background grey levels: several faces, several shades.
  std::set<int> shades;
  for (int y = 0; y < img->height; ++y) {
    for (int x = 0; x < img->width; ++x) {
      Rgb p = img->At(x, y);
      if (!(p == rs.background)) shades.insert(p.r);
    }
  }
  EXPECT_GE(shades.size(), 2u);
}

TEST(Render3dTest, SupersamplingSmoothsEdgesAndKeepsSize) {
  Mesh cyl = MakeCylinder(0.2f, 0.05f, 32);
  std::vector<Instance> scene = {{&cyl, {{0, 0, 0}, {0, 0, 0, 1}}, {0, 0, 255}}};
  RenderSettings rs;
  rs.width = rs.height = 64;
  rs.background = {255, 255, 255};
  rs.supersample = true;
  absl::StatusOr<Image> img = Render(scene, TopDown(), rs);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img->rgb.size(), 64u * 64u * 3u);
  int partial = 0;  // edge pixels mixing blue and white
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      Rgb p = img->At(x, y);
      if (p.r > 10 && p.r < 245) ++partial;
    }
  }
  EXPECT_GT(partial, 0);
}

TEST(Render3dTest, CameraMovesTheImage) {
  Mesh box = MakeBox({0.05f, 0.05f, 0.05f});
  std::vector<Instance> scene = {{&box, {{0, 0, 0}, {0, 0, 0, 1}}, {255, 255, 0}}};
  RenderSettings rs;
  rs.width = rs.height = 64;
  Camera a = TopDown();
  Camera b = a;
  b.target = {0.2f, 0, 0};
  b.eye = {0.2f, -0.001f, 1.0f};
  auto ia = Render(scene, a, rs);
  auto ib = Render(scene, b, rs);
  ASSERT_TRUE(ia.ok() && ib.ok());
  EXPECT_NE(ia->rgb, ib->rgb);
  EXPECT_EQ(ia->At(32, 32).b, 0);            // box under the centre in a
  EXPECT_EQ(ib->At(32, 32), rs.background);  // moved out of the centre in b
}

TEST(Render3dTest, ClipsGeometryBehindTheCamera) {
  Mesh floor = MakeBox({5, 5, 0.01f});  // extends behind the eye
  std::vector<Instance> scene = {{&floor, {{0, 0, -0.01f}, {0, 0, 0, 1}}, {0, 200, 0}}};
  Camera c;
  c.eye = {0, 0, 0.3f};
  c.target = {0, 1, 0.2f};
  RenderSettings rs;
  rs.width = rs.height = 48;
  auto img = Render(scene, c, rs);
  ASSERT_TRUE(img.ok());
  EXPECT_GT(img->At(24, 47).g, 0);  // floor fills the bottom
}

TEST(Render3dTest, RejectsBadInput) {
  Mesh box = MakeBox({0.05f, 0.05f, 0.05f});
  std::vector<Instance> scene = {{&box, {}, {1, 2, 3}}};
  RenderSettings rs;
  rs.width = 0;
  EXPECT_EQ(Render(scene, TopDown(), rs).status().code(), absl::StatusCode::kInvalidArgument);
  rs.width = 10;
  Camera bad;
  bad.eye = bad.target;
  EXPECT_EQ(Render(scene, bad, rs).status().code(), absl::StatusCode::kInvalidArgument);
  std::vector<Instance> null_scene = {{nullptr, {}, {}}};
  EXPECT_FALSE(Render(null_scene, TopDown(), rs).ok());
}

TEST(Render3dTest, EncodesPngAndJpegThatDecodeBack) {
  Mesh box = MakeBox({0.05f, 0.05f, 0.05f});
  std::vector<Instance> scene = {{&box, {}, {255, 0, 0}}};
  RenderSettings rs;
  rs.width = 80;
  rs.height = 60;
  auto img = Render(scene, TopDown(), rs);
  ASSERT_TRUE(img.ok());
  for (const char* fmt : {"png", "jpeg"}) {
    absl::StatusOr<EncodedImage> enc = Encode(*img, fmt);
    ASSERT_TRUE(enc.ok()) << enc.status();
    EXPECT_EQ(enc->mime_type, std::string("image/") + fmt);
    absl::StatusOr<cv::Mat> decoded = image::DecodeImage(enc->bytes);
    ASSERT_TRUE(decoded.ok()) << decoded.status();
    const cv::Mat& back = *decoded;
    EXPECT_EQ(back.cols, 80);
    EXPECT_EQ(back.rows, 60);
    cv::Vec3b px = back.at<cv::Vec3b>(30, 40);  // BGR
    EXPECT_GT(px[2], 100);
    EXPECT_LT(px[1], 60);
  }
  // PNG is lossless: the same pixels come back.
  auto png = Encode(*img, "png");
  cv::Mat back = *image::DecodeImage(png->bytes);
  EXPECT_EQ(back.at<cv::Vec3b>(0, 0)[2], rs.background.r);
  EXPECT_EQ(Encode(*img, "gif").status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace symbolizer::sim::render3d
