// EncodeGif checked by an independent decoder (giflib's DGifSlurp): frame count, delays, the
// loop extension and every pixel of every frame, composed as a GIF viewer does; and FrameStrip's
// layout.
#include "sim/render/gif.h"

#include <gif_lib.h>

#include <cstring>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "core/image/image_codec.h"
#include "gtest/gtest.h"
#include "sim/render/strip.h"

namespace symbolizer::sim::render {
namespace {

struct Decoded {
  std::vector<cv::Mat> frames;  // BGR, composed over the previous frame
  std::vector<int> delays_cs;
  int loop_count = -1;  // -1: no NETSCAPE2.0 extension
  int error = 0;
};

struct Reader {
  const std::string* bytes;
  size_t at = 0;
};

int ReadFromString(GifFileType* gif, GifByteType* buffer, int n) {
  Reader* r = static_cast<Reader*>(gif->UserData);
  const size_t take = std::min(static_cast<size_t>(n), r->bytes->size() - r->at);
  std::memcpy(buffer, r->bytes->data() + r->at, take);
  r->at += take;
  return static_cast<int>(take);
}

Decoded Decode(const std::string& bytes) {
  Decoded d;
  Reader reader{&bytes};
  GifFileType* gif = DGifOpen(&reader, ReadFromString, &d.error);
  if (gif == nullptr) return d;
  if (DGifSlurp(gif) != GIF_OK) {
    d.error = gif->Error;
    DGifCloseFile(gif, nullptr);
    return d;
  }
  cv::Mat canvas(gif->SHeight, gif->SWidth, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int i = 0; i < gif->ImageCount; ++i) {
    const SavedImage& image = gif->SavedImages[i];
    for (int e = 0; e + 1 < image.ExtensionBlockCount; ++e) {
      const ExtensionBlock& b = image.ExtensionBlocks[e];
      if (b.Function == APPLICATION_EXT_FUNC_CODE && b.ByteCount == 11 &&
          std::memcmp(b.Bytes, "NETSCAPE2.0", 11) == 0) {
        const ExtensionBlock& sub = image.ExtensionBlocks[e + 1];
        if (sub.ByteCount >= 3 && sub.Bytes[0] == 1)
          d.loop_count = sub.Bytes[1] | sub.Bytes[2] << 8;
      }
    }
    GraphicsControlBlock gcb;
    d.delays_cs.push_back(DGifSavedExtensionToGCB(gif, i, &gcb) == GIF_OK ? gcb.DelayTime : -1);
    const ColorMapObject* map =
        image.ImageDesc.ColorMap ? image.ImageDesc.ColorMap : gif->SColorMap;
    const GifImageDesc& desc = image.ImageDesc;
    for (int y = 0; y < desc.Height; ++y) {
      for (int x = 0; x < desc.Width; ++x) {
        const GifColorType c = map->Colors[image.RasterBits[y * desc.Width + x]];
        canvas.at<cv::Vec3b>(desc.Top + y, desc.Left + x) = cv::Vec3b(c.Blue, c.Green, c.Red);
      }
    }
    d.frames.push_back(canvas.clone());
  }
  DGifCloseFile(gif, nullptr);
  return d;
}

double MaxChannelError(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  double max = 0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &max);
  return max;
}

// A few flat blocks, one of which moves per frame: what a sprite plan looks like.
std::vector<cv::Mat> MovingBlockFrames(int n) {
  std::vector<cv::Mat> frames;
  for (int i = 0; i < n; ++i) {
    cv::Mat f(60, 90, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::rectangle(f, cv::Rect(5, 40, 20, 15), cv::Scalar(40, 40, 200), cv::FILLED);
    cv::rectangle(f, cv::Rect(10 + 12 * i, 10, 18, 18), cv::Scalar(200, 120, 30), cv::FILLED);
    frames.push_back(f);
  }
  return frames;
}

TEST(GifTest, FlatFramesRoundTripExactly) {
  const std::vector<cv::Mat> frames = MovingBlockFrames(5);
  GifOptions options;
  options.delay_ms = 700;
  absl::StatusOr<std::string> gif = EncodeGif(frames, options);
  ASSERT_TRUE(gif.ok()) << gif.status();
  EXPECT_EQ(gif->substr(0, 6), "GIF89a");
  const Decoded d = Decode(*gif);
  ASSERT_EQ(d.error, 0) << GifErrorString(d.error);
  ASSERT_EQ(d.frames.size(), frames.size());
  EXPECT_EQ(d.loop_count, 0);
  for (size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(d.delays_cs[i], 70) << "frame " << i;
    EXPECT_EQ(MaxChannelError(d.frames[i], frames[i]), 0) << "frame " << i;
  }
}

TEST(GifTest, OnlyTheChangedRectangleIsStoredAfterTheFirstFrame) {
  std::vector<cv::Mat> frames = MovingBlockFrames(2);
  frames.push_back(frames.back().clone());  // an unchanged step
  const absl::StatusOr<std::string> gif = EncodeGif(frames);
  ASSERT_TRUE(gif.ok()) << gif.status();
  const Decoded d = Decode(*gif);
  ASSERT_EQ(d.frames.size(), 3u);
  for (size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(MaxChannelError(d.frames[i], frames[i]), 0);
  // The whole animation is smaller than three full frames would be.
  absl::StatusOr<std::string> one = EncodeGif({frames[0]});
  ASSERT_TRUE(one.ok());
  EXPECT_LT(gif->size(), 2 * one->size());
}

TEST(GifTest, ManyColoursAreQuantisedCloselyAndLongStreamsDecode) {
  // A smooth gradient plus noise: thousands of colours, and enough pixels that the LZW table
  // fills and is cleared many times.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> noise(-6, 6);
  std::vector<cv::Mat> frames;
  for (int f = 0; f < 3; ++f) {
    cv::Mat m(200, 256, CV_8UC3);
    for (int y = 0; y < m.rows; ++y) {
      for (int x = 0; x < m.cols; ++x) {
        auto ch = [&](int v) { return cv::saturate_cast<uchar>(v + noise(rng)); };
        m.at<cv::Vec3b>(y, x) = cv::Vec3b(ch(x), ch(y + 40 * f), ch((x + y) / 2));
      }
    }
    frames.push_back(m);
  }
  const absl::StatusOr<std::string> gif = EncodeGif(frames);
  ASSERT_TRUE(gif.ok()) << gif.status();
  const Decoded d = Decode(*gif);
  ASSERT_EQ(d.error, 0) << GifErrorString(d.error);
  ASSERT_EQ(d.frames.size(), 3u);
  for (size_t i = 0; i < frames.size(); ++i) {
    cv::Mat diff;
    cv::absdiff(d.frames[i], frames[i], diff);
    const cv::Scalar mean = cv::mean(diff);
    // 256 colours for a ~16M-colour cube: a few levels off on average, never wildly off.
    EXPECT_LT((mean[0] + mean[1] + mean[2]) / 3, 12.0) << "frame " << i;
    EXPECT_LT(MaxChannelError(d.frames[i], frames[i]), 80) << "frame " << i;
  }
}

TEST(GifTest, GreyAndTinyFramesAndLoopCount) {
  cv::Mat grey(3, 2, CV_8UC1, cv::Scalar(17));
  grey.at<uchar>(1, 1) = 200;
  GifOptions options;
  options.loop_count = 3;
  options.delay_ms = 1234;  // rounded to centiseconds
  const absl::StatusOr<std::string> gif = EncodeGif({grey}, options);
  ASSERT_TRUE(gif.ok()) << gif.status();
  const Decoded d = Decode(*gif);
  ASSERT_EQ(d.frames.size(), 1u);
  EXPECT_EQ(d.loop_count, 3);
  EXPECT_EQ(d.delays_cs[0], 123);
  cv::Mat expected;
  cv::cvtColor(grey, expected, cv::COLOR_GRAY2BGR);
  EXPECT_EQ(MaxChannelError(d.frames[0], expected), 0);
}

TEST(GifTest, BadFramesAreInvalidArguments) {
  EXPECT_EQ(EncodeGif({}).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodeGif({cv::Mat()}).status().code(), absl::StatusCode::kInvalidArgument);
  const cv::Mat a(10, 10, CV_8UC3, cv::Scalar(1, 2, 3));
  const cv::Mat b(10, 11, CV_8UC3, cv::Scalar(1, 2, 3));
  EXPECT_EQ(EncodeGif({a, b}).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodeGif({cv::Mat(4, 4, CV_32FC3)}).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(GifTest, SameFramesGiveSameBytes) {
  const std::vector<cv::Mat> frames = MovingBlockFrames(3);
  EXPECT_EQ(*EncodeGif(frames), *EncodeGif(frames));
}

TEST(StripTest, WrapsIntoRowsWithGaps) {
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 5; ++i) frames.emplace_back(20, 30, CV_8UC3, cv::Scalar(10 * i, 0, 0));
  StripOptions options;
  options.columns = 2;
  options.gap = 4;
  options.background = cv::Scalar(1, 2, 3);
  const cv::Mat strip = FrameStrip(frames, options);
  // 2 columns, 3 rows.
  EXPECT_EQ(strip.cols, 2 * 30 + 3 * 4);
  EXPECT_EQ(strip.rows, 3 * 20 + 4 * 4);
  // Frame 3 is row 1, column 1; the empty last cell is background.
  EXPECT_EQ(strip.at<cv::Vec3b>(4 + 24 + 5, 4 + 34 + 5), cv::Vec3b(30, 0, 0));
  EXPECT_EQ(strip.at<cv::Vec3b>(4 + 48 + 5, 4 + 34 + 5), cv::Vec3b(1, 2, 3));
  EXPECT_EQ(strip.at<cv::Vec3b>(4 + 48 + 5, 4 + 5), cv::Vec3b(40, 0, 0));
  EXPECT_EQ(strip.at<cv::Vec3b>(2, 2), cv::Vec3b(1, 2, 3));
}

TEST(StripTest, OneRowWithoutGapIsFramesTimesWidth) {
  std::vector<cv::Mat> frames(4, cv::Mat(16, 24, CV_8UC3, cv::Scalar(9, 9, 9)));
  StripOptions options;
  options.gap = 0;
  const cv::Mat strip = FrameStrip(frames, options);
  EXPECT_EQ(strip.cols, 4 * 24);
  EXPECT_EQ(strip.rows, 16);
  // More columns than frames is one row.
  options.columns = 10;
  EXPECT_EQ(FrameStrip(frames, options).size(), strip.size());
  EXPECT_TRUE(FrameStrip({}, options).empty());
}

}  // namespace
}  // namespace symbolizer::sim::render
