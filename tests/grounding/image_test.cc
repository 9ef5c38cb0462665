// Image preparation: MIME sniffing, resizing and re-encoding with OpenCV.
#include "core/grounding/vlm/image.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "tests/grounding/grounding_test_util.h"
#include "tests/testing/test_files.h"

namespace symbolizer::vlm {
namespace {

std::string Encode(const cv::Mat& m, const char* ext) {
  std::vector<uchar> buf;
  EXPECT_TRUE(cv::imencode(ext, m, buf));
  return std::string(buf.begin(), buf.end());
}

TEST(ImageTest, ProdgJpegStaysJpegAtItsSize) {
  std::string raw = ReadTestFile(
      ::symbolizer::testing::ProdgDir("hanoi") + "/observations/problem1.jpg");
  EXPECT_EQ(SniffImageMime(raw), "image/jpeg");
  auto prepared = PrepareImage(raw, 768);
  ASSERT_TRUE(prepared.ok()) << prepared.status();
  EXPECT_EQ(prepared->mime_type, "image/jpeg");
  EXPECT_EQ(SniffImageMime(prepared->bytes), "image/jpeg");
  EXPECT_EQ(prepared->width, 512);
  EXPECT_EQ(prepared->height, 512);
  EXPECT_EQ(prepared->bytes, raw);  // no resize needed: passed through, no second generation
  auto smaller = PrepareImage(raw, 256);
  ASSERT_TRUE(smaller.ok());
  EXPECT_EQ(smaller->mime_type, "image/jpeg");
  EXPECT_EQ(smaller->width, 256);
  EXPECT_NE(smaller->bytes, raw);
}

TEST(ImageTest, ResizesKeepingAspectAndPngStaysPng) {
  cv::Mat wide(200, 800, CV_8UC3, cv::Scalar(10, 200, 30));
  auto prepared = PrepareImage(Encode(wide, ".png"), 400);
  ASSERT_TRUE(prepared.ok()) << prepared.status();
  EXPECT_EQ(prepared->mime_type, "image/png");
  EXPECT_EQ(prepared->width, 400);
  EXPECT_EQ(prepared->height, 100);
  cv::Mat back = cv::imdecode(std::vector<uchar>(prepared->bytes.begin(), prepared->bytes.end()),
                              cv::IMREAD_COLOR);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(back.cols, 400);
  EXPECT_EQ(back.at<cv::Vec3b>(50, 200), cv::Vec3b(10, 200, 30));
}

TEST(ImageTest, BmpBecomesPng) {
  cv::Mat m(20, 30, CV_8UC3, cv::Scalar(1, 2, 3));
  auto prepared = PrepareImage(Encode(m, ".bmp"), 0);
  ASSERT_TRUE(prepared.ok()) << prepared.status();
  EXPECT_EQ(prepared->mime_type, "image/png");
  EXPECT_EQ(SniffImageMime(prepared->bytes), "image/png");
}

TEST(ImageTest, GarbageIsInvalidArgument) {
  EXPECT_EQ(PrepareImage("hello", 512).status().code(), absl::StatusCode::kInvalidArgument);
  // A JPEG header with nothing behind it.
  EXPECT_EQ(PrepareImage(std::string("\xFF\xD8\xFF\xE0garbage", 11), 512).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(PrepareImage("", 512).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace symbolizer::vlm
