#include "sim/render/image.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace symbolizer::sim::render {

absl::StatusOr<ImageFormat> ParseImageFormat(absl::string_view name) {
  const std::string lower = absl::AsciiStrToLower(name);
  if (lower.empty() || lower == "png") return ImageFormat::kPng;
  if (lower == "jpeg" || lower == "jpg") return ImageFormat::kJpeg;
  return absl::InvalidArgumentError(
      absl::StrCat("unknown image format '", name, "'; expected png or jpeg"));
}

absl::string_view MimeType(ImageFormat format) {
  return format == ImageFormat::kJpeg ? "image/jpeg" : "image/png";
}

absl::StatusOr<ImageFormat> FormatForPath(absl::string_view path) {
  const std::string lower = absl::AsciiStrToLower(path);
  if (absl::EndsWith(lower, ".png")) return ImageFormat::kPng;
  if (absl::EndsWith(lower, ".jpg") || absl::EndsWith(lower, ".jpeg")) return ImageFormat::kJpeg;
  return absl::InvalidArgumentError(
      absl::StrCat("cannot tell the image format of '", path, "'; use .png, .jpg or .jpeg"));
}

absl::StatusOr<std::string> EncodeImage(const cv::Mat& image, ImageFormat format,
                                        const EncodeOptions& options) {
  if (image.empty()) return absl::InvalidArgumentError("cannot encode an empty image");
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    return absl::InvalidArgumentError("only 8-bit grey or BGR images can be encoded");
  }
  std::vector<int> params;
  const char* ext = ".png";
  if (format == ImageFormat::kPng) {
    params = {cv::IMWRITE_PNG_COMPRESSION, std::clamp(options.png_compression, 0, 9)};
  } else {
    ext = ".jpg";
    params = {cv::IMWRITE_JPEG_QUALITY, std::clamp(options.jpeg_quality, 1, 100)};
  }
  std::vector<uchar> buffer;
  bool ok = false;
  try {  // OpenCV reports codec failures by exception; keep them inside this function.
    ok = cv::imencode(ext, image, buffer, params);
  } catch (const cv::Exception& e) {
    return absl::InternalError(absl::StrCat("image encoding failed: ", e.what()));
  }
  if (!ok) return absl::InternalError("image encoding failed");
  return std::string(buffer.begin(), buffer.end());
}

absl::StatusOr<cv::Mat> DecodeImage(absl::string_view bytes) {
  if (bytes.empty()) return absl::InvalidArgumentError("no image bytes to decode");
  std::vector<uchar> buffer(bytes.begin(), bytes.end());
  cv::Mat image;
  try {
    image = cv::imdecode(buffer, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("cannot decode image: ", e.what()));
  }
  if (image.empty()) return absl::InvalidArgumentError("cannot decode image (not PNG or JPEG?)");
  return image;
}

cv::Mat HorizontalStrip(absl::Span<const cv::Mat> images, int gap, const cv::Scalar& background) {
  gap = std::max(gap, 0);
  int height = 0;
  for (const cv::Mat& m : images) height = std::max(height, m.rows);
  if (images.empty() || height == 0) return cv::Mat();
  std::vector<cv::Mat> scaled;
  int width = gap;
  for (const cv::Mat& m : images) {
    if (m.empty()) continue;
    cv::Mat bgr;
    if (m.channels() == 1) {
      cv::cvtColor(m, bgr, cv::COLOR_GRAY2BGR);
    } else if (m.channels() == 4) {
      cv::cvtColor(m, bgr, cv::COLOR_BGRA2BGR);
    } else {
      bgr = m;
    }
    if (bgr.rows != height) {
      const int w = std::max(1, static_cast<int>(std::lround(
                                    static_cast<double>(bgr.cols) * height / bgr.rows)));
      cv::Mat resized;
      cv::resize(bgr, resized, cv::Size(w, height), 0, 0, cv::INTER_AREA);
      bgr = resized;
    }
    width += bgr.cols + gap;
    scaled.push_back(bgr);
  }
  cv::Mat strip(height + 2 * gap, width, CV_8UC3, background);
  int x = gap;
  for (const cv::Mat& m : scaled) {
    m.copyTo(strip(cv::Rect(x, gap, m.cols, m.rows)));
    x += m.cols + gap;
  }
  return strip;
}

}  // namespace symbolizer::sim::render
