// Image preparation: decoding, resizing and re-encoding for a VLM prompt.
#include "core/grounding/vlm/image.h"

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/image/image_codec.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/render/gif.h"
#include "tests/grounding/grounding_test_util.h"
#include "tests/testing/test_files.h"

namespace symbolizer::vlm {
namespace {

using image::SniffMimeType;

std::string EncodePng(const cv::Mat& m) { return *image::EncodeImage(m, image::ImageFormat::kPng); }

TEST(ImageTest, ProdgJpegStaysJpegAtItsSize) {
  std::string raw =
      ReadTestFile(::symbolizer::testing::ProdgDir("hanoi") + "/observations/problem1.jpg");
  EXPECT_EQ(SniffMimeType(raw), "image/jpeg");
  auto prepared = PrepareImage(raw, 768);
  ASSERT_TRUE(prepared.ok()) << prepared.status();
  EXPECT_EQ(prepared->mime_type, "image/jpeg");
  EXPECT_EQ(SniffMimeType(prepared->bytes), "image/jpeg");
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
  auto prepared = PrepareImage(EncodePng(wide), 400);
  ASSERT_TRUE(prepared.ok()) << prepared.status();
  EXPECT_EQ(prepared->mime_type, "image/png");
  EXPECT_EQ(prepared->width, 400);
  EXPECT_EQ(prepared->height, 100);
  cv::Mat back = *image::DecodeImage(prepared->bytes);
  EXPECT_EQ(back.cols, 400);
  EXPECT_EQ(back.at<cv::Vec3b>(50, 200), cv::Vec3b(10, 200, 30));
}

TEST(ImageTest, GifBecomesPngAndBmpIsRefusedByName) {
  cv::Mat m(20, 30, CV_8UC3, cv::Scalar(1, 2, 3));
  const std::string gif = *sim::render::EncodeGif({m});
  auto prepared = PrepareImage(gif, 0);
  ASSERT_TRUE(prepared.ok()) << prepared.status();
  EXPECT_EQ(prepared->mime_type, "image/png");
  EXPECT_EQ(SniffMimeType(prepared->bytes), "image/png");
  auto bmp = PrepareImage(std::string("BM\x36\x00\x00\x00\x00\x00", 8), 0);
  EXPECT_EQ(bmp.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(bmp.status().message(), ::testing::HasSubstr("image/bmp"));
  EXPECT_THAT(bmp.status().message(), ::testing::HasSubstr("send PNG, JPEG, WebP or GIF"));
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
