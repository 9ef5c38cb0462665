// The image codecs on real encodings: our PNG writer and libjpeg-turbo round trips, a real ProDG
// photo, WebP, GIF (interlaced, offset frames, transparency), CMYK JPEG, and refused input.
#include "core/image/image_codec.h"

#include <gif_lib.h>
#include <jpeglib.h>
#include <webp/encode.h>
#include <zlib.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/test_files.h"

namespace symbolizer::image {
namespace {

using ::testing::HasSubstr;

cv::Mat Pattern(int rows, int cols) {
  cv::Mat m(rows, cols, CV_8UC3, cv::Scalar(10, 200, 30));
  m(cv::Rect(cols / 4, rows / 4, cols / 2, rows / 2)).setTo(cv::Scalar(255, 0, 0));
  return m;
}

double MaxDifference(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_INF); }

TEST(ImageCodecTest, FormatsAndMimeTypes) {
  EXPECT_EQ(*ParseImageFormat("PNG"), ImageFormat::kPng);
  EXPECT_EQ(*ParseImageFormat(""), ImageFormat::kPng);
  EXPECT_EQ(*ParseImageFormat("jpg"), ImageFormat::kJpeg);
  EXPECT_EQ(ParseImageFormat("gif").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(MimeType(ImageFormat::kPng), "image/png");
  EXPECT_EQ(MimeType(ImageFormat::kJpeg), "image/jpeg");
  EXPECT_EQ(*FormatForPath("a/b.JPEG"), ImageFormat::kJpeg);
  EXPECT_FALSE(FormatForPath("a/b.bmp").ok());
  EXPECT_EQ(SniffMimeType("GIF89a..."), "image/gif");
  EXPECT_EQ(SniffMimeType("BM...."), "image/bmp");
  EXPECT_EQ(SniffMimeType("hello"), "");
}

TEST(ImageCodecTest, PngIsLosslessAndDeterministicAtEveryLevel) {
  const cv::Mat m = Pattern(40, 60);
  absl::StatusOr<std::string> png = EncodeImage(m, ImageFormat::kPng);
  ASSERT_TRUE(png.ok()) << png.status();
  EXPECT_EQ(png->substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(MaxDifference(*DecodeImage(*png), m), 0);
  EXPECT_EQ(*EncodeImage(m, ImageFormat::kPng), *png);
  cv::Mat noise(37, 53, CV_8UC3);  // odd sizes, incompressible rows
  cv::randu(noise, 0, 256);
  for (int level : {0, 1, 9}) {
    absl::StatusOr<std::string> bytes = EncodeImage(noise, ImageFormat::kPng, {level, 90});
    ASSERT_TRUE(bytes.ok());
    EXPECT_EQ(MaxDifference(*DecodeImage(*bytes), noise), 0) << level;
  }
  cv::Mat grey(31, 17, CV_8UC1);
  cv::randu(grey, 0, 256);
  absl::StatusOr<std::string> grey_png = EncodeImage(grey, ImageFormat::kPng);
  ASSERT_TRUE(grey_png.ok());
  EXPECT_EQ((*grey_png)[25], 0) << "IHDR colour type: grey";
  cv::Mat grey_as_bgr;
  cv::merge(std::vector<cv::Mat>{grey, grey, grey}, grey_as_bgr);
  EXPECT_EQ(MaxDifference(*DecodeImage(*grey_png), grey_as_bgr), 0);
}

TEST(ImageCodecTest, JpegRoundTripIsCloseAndDeterministic) {
  const cv::Mat m = Pattern(64, 96);
  absl::StatusOr<std::string> jpeg = EncodeImage(m, ImageFormat::kJpeg, {1, 95});
  ASSERT_TRUE(jpeg.ok()) << jpeg.status();
  EXPECT_EQ(jpeg->substr(0, 3), std::string("\xff\xd8\xff", 3));
  EXPECT_EQ(*EncodeImage(m, ImageFormat::kJpeg, {1, 95}), *jpeg);
  absl::StatusOr<cv::Mat> back = DecodeImage(*jpeg);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->size(), m.size());
  // Away from the colour edges the pixels survive quality 95 almost exactly.
  EXPECT_LT(MaxDifference((*back)(cv::Rect(0, 0, 16, 8)), m(cv::Rect(0, 0, 16, 8))), 6);
  EXPECT_LT(EncodeImage(m, ImageFormat::kJpeg, {1, 20})->size(), jpeg->size());
  cv::Mat grey(20, 30, CV_8UC1, cv::Scalar(128));
  absl::StatusOr<cv::Mat> grey_back = DecodeImage(*EncodeImage(grey, ImageFormat::kJpeg));
  ASSERT_TRUE(grey_back.ok());
  EXPECT_EQ(grey_back->type(), CV_8UC3);
  EXPECT_LT(MaxDifference(*grey_back, cv::Mat(20, 30, CV_8UC3, cv::Scalar(128, 128, 128))), 3);
}

TEST(ImageCodecTest, DecodesARealProdgPhoto) {
  const std::string raw = ReadTestFile(SharedDataPath("prodg/hanoi/observations/problem1.jpg"));
  absl::StatusOr<cv::Mat> image = DecodeImage(raw);
  ASSERT_TRUE(image.ok()) << image.status();
  EXPECT_EQ(image->size(), cv::Size(512, 512));
  EXPECT_GT(cv::norm(*image, cv::NORM_L1), 0);  // not a black frame
}

TEST(ImageCodecTest, CmykJpegBecomesBgr) {
  // A 2x1 Adobe-style (inverted) CMYK JPEG: pure cyan ink, then no ink at all.
  jpeg_compress_struct info{};
  jpeg_error_mgr errors;
  info.err = jpeg_std_error(&errors);
  jpeg_create_compress(&info);
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&info, &buffer, &size);
  info.image_width = 16;
  info.image_height = 8;
  info.input_components = 4;
  info.in_color_space = JCS_CMYK;
  jpeg_set_defaults(&info);
  jpeg_set_quality(&info, 100, TRUE);
  jpeg_start_compress(&info, TRUE);
  std::vector<JSAMPLE> row(16 * 4);
  for (int x = 0; x < 16; ++x) {
    const bool cyan = x < 8;
    row[4 * x] = cyan ? 0 : 255;  // inverted: 0 is full ink
    row[4 * x + 1] = 255;
    row[4 * x + 2] = 255;
    row[4 * x + 3] = 255;
  }
  while (info.next_scanline < info.image_height) {
    JSAMPROW r = row.data();
    jpeg_write_scanlines(&info, &r, 1);
  }
  jpeg_finish_compress(&info);
  jpeg_destroy_compress(&info);
  const std::string bytes(reinterpret_cast<const char*>(buffer), size);
  free(buffer);
  absl::StatusOr<cv::Mat> image = DecodeImage(bytes);
  ASSERT_TRUE(image.ok()) << image.status();
  const cv::Vec3b cyan = image->at<cv::Vec3b>(4, 2), white = image->at<cv::Vec3b>(4, 13);
  EXPECT_GT(cyan[0], 240);  // blue
  EXPECT_GT(cyan[1], 240);  // green
  EXPECT_LT(cyan[2], 15);   // no red
  EXPECT_GT(white[2], 240);
}

TEST(ImageCodecTest, WebpLosslessDecodes) {
  const cv::Mat m = Pattern(24, 40);
  uint8_t* out = nullptr;
  const size_t size = WebPEncodeLosslessBGR(m.data, m.cols, m.rows, static_cast<int>(m.step), &out);
  ASSERT_GT(size, 0u);
  const std::string bytes(reinterpret_cast<const char*>(out), size);
  WebPFree(out);
  EXPECT_EQ(SniffMimeType(bytes), "image/webp");
  absl::StatusOr<cv::Mat> back = DecodeImage(bytes);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(MaxDifference(*back, m), 0);
}

int AppendGif(GifFileType* gif, const GifByteType* data, int n) {
  static_cast<std::string*>(gif->UserData)->append(reinterpret_cast<const char*>(data), n);
  return n;
}

// A GIF of a 12x10 screen with one 8x6 frame at (2, 3): colour index (x + y) % 3 of a red,
// green, blue palette, index 2 (blue) transparent when `transparent_blue`.
std::string MakeGif(bool interlaced, bool transparent_blue) {
  std::string out;
  int error = 0;
  GifFileType* gif = EGifOpen(&out, AppendGif, &error);
  GifColorType colors[4] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {0, 0, 0}};
  ColorMapObject* map = GifMakeMapObject(4, colors);
  EGifSetGifVersion(gif, true);
  EGifPutScreenDesc(gif, 12, 10, 2, 0, map);
  if (transparent_blue) {
    GraphicsControlBlock control{};
    control.TransparentColor = 2;
    GifByteType extension[4];
    EGifGCBToExtension(&control, extension);
    EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, 4, extension);
  }
  EGifPutImageDesc(gif, 2, 3, 8, 6, interlaced, nullptr);
  std::vector<int> order;
  if (interlaced) {
    for (int start_step : {0, 4, 2, 1}) {
      const int step = start_step == 0 ? 8 : start_step == 4 ? 8 : start_step == 2 ? 4 : 2;
      for (int y = start_step; y < 6; y += step) order.push_back(y);
    }
  } else {
    for (int y = 0; y < 6; ++y) order.push_back(y);
  }
  for (int y : order) {
    GifPixelType line[8];
    for (int x = 0; x < 8; ++x) line[x] = static_cast<GifPixelType>((x + y) % 3);
    EGifPutLine(gif, line, 8);
  }
  EGifCloseFile(gif, &error);
  GifFreeMapObject(map);
  return out;
}

TEST(ImageCodecTest, GifFirstFrameOnItsScreen) {
  const cv::Vec3b kRgbAsBgr[3] = {{0, 0, 255}, {0, 255, 0}, {255, 0, 0}};
  const cv::Vec3b kWhite(255, 255, 255);
  for (bool interlaced : {false, true}) {
    absl::StatusOr<cv::Mat> image = DecodeImage(MakeGif(interlaced, false));
    ASSERT_TRUE(image.ok()) << image.status();
    ASSERT_EQ(image->size(), cv::Size(12, 10));
    EXPECT_EQ(image->at<cv::Vec3b>(0, 0), kWhite);  // outside the frame
    for (int y = 0; y < 6; ++y) {
      for (int x = 0; x < 8; ++x) {
        ASSERT_EQ(image->at<cv::Vec3b>(3 + y, 2 + x), kRgbAsBgr[(x + y) % 3])
            << "interlaced " << interlaced << " at " << x << "," << y;
      }
    }
  }
  absl::StatusOr<cv::Mat> holes = DecodeImage(MakeGif(false, true));
  ASSERT_TRUE(holes.ok()) << holes.status();
  EXPECT_EQ(holes->at<cv::Vec3b>(3 + 0, 2 + 2), kWhite);  // (2 + 0) % 3 == 2: transparent
  EXPECT_EQ(holes->at<cv::Vec3b>(3 + 0, 2 + 0), kRgbAsBgr[0]);
}

// A PNG whose header claims `width` x `height` (with a correct CRC), over a tiny real image.
std::string PngClaiming(uint32_t width, uint32_t height) {
  std::string png = *EncodeImage(Pattern(4, 4), ImageFormat::kPng);
  for (int i = 0; i < 4; ++i) {
    png[16 + i] = static_cast<char>(width >> (24 - 8 * i));
    png[20 + i] = static_cast<char>(height >> (24 - 8 * i));
  }
  const uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(png.data() + 12), 17);
  for (int i = 0; i < 4; ++i) png[29 + i] = static_cast<char>(crc >> (24 - 8 * i));
  return png;
}

TEST(ImageCodecTest, RefusesWhatItCannotOrShouldNotDecode) {
  const auto refused = [](absl::string_view bytes) {
    absl::StatusOr<cv::Mat> image = DecodeImage(bytes);
    EXPECT_FALSE(image.ok());
    return image.status();
  };
  EXPECT_EQ(refused("").code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(refused("not an image").message(), HasSubstr("send PNG, JPEG, WebP or GIF"));
  EXPECT_THAT(refused("BM\x36\x00\x00\x00").message(), HasSubstr("image/bmp"));
  // Truncated files of every format.
  const std::string png = *EncodeImage(Pattern(30, 30), ImageFormat::kPng);
  const std::string jpeg = *EncodeImage(Pattern(30, 30), ImageFormat::kJpeg);
  const std::string gif = MakeGif(false, false);
  for (const std::string& whole : {png, jpeg, gif}) {
    EXPECT_EQ(refused(whole.substr(0, 12)).code(), absl::StatusCode::kInvalidArgument);
  }
  EXPECT_EQ(refused(std::string("\xFF\xD8\xFF\xE0garbage", 11)).code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(refused("RIFF\x10\x00\x00\x00WEBPVP8 garbage").code(),
            absl::StatusCode::kInvalidArgument);
  // A header claiming 100,000 x 100,000 pixels is refused before anything is allocated.
  EXPECT_THAT(refused(PngClaiming(100000, 100000)).message(), HasSubstr("larger than the limit"));
  EXPECT_FALSE(EncodeImage(cv::Mat(), ImageFormat::kPng).ok());
  EXPECT_FALSE(EncodeImage(cv::Mat(4, 4, CV_32FC3), ImageFormat::kPng).ok());
}

}  // namespace
}  // namespace symbolizer::image
