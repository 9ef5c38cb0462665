#include "core/grounding/vlm/image.h"

#include <algorithm>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace symbolizer::vlm {

std::string SniffImageMime(absl::string_view b) {
  if (absl::StartsWith(b, "\xFF\xD8\xFF")) return "image/jpeg";
  if (absl::StartsWith(b, "\x89PNG\r\n\x1A\n")) return "image/png";
  if (b.size() >= 12 && absl::StartsWith(b, "RIFF") && b.substr(8, 4) == "WEBP") {
    return "image/webp";
  }
  if (absl::StartsWith(b, "GIF87a") || absl::StartsWith(b, "GIF89a")) return "image/gif";
  if (absl::StartsWith(b, "BM")) return "image/bmp";
  return "";
}

namespace {

absl::StatusOr<PreparedImage> Prepare(absl::string_view bytes, int max_side) {
  std::string mime = SniffImageMime(bytes);
  if (mime.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("observation image (", bytes.size(), " bytes) is not a known image format"));
  }
  // imdecode only reads the buffer; the const_cast is for OpenCV's non-const Mat constructor.
  cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8UC1,
              const_cast<char*>(bytes.data()));
  cv::Mat image = cv::imdecode(raw, cv::IMREAD_COLOR);
  if (image.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("observation image (", mime, ", ", bytes.size(), " bytes) does not decode"));
  }
  int longest = std::max(image.cols, image.rows);
  bool resized = max_side > 0 && longest > max_side;
  if (resized) {
    double scale = static_cast<double>(max_side) / longest;
    cv::Mat resized;
    cv::resize(image, resized,
               cv::Size(std::max(1, static_cast<int>(image.cols * scale + 0.5)),
                        std::max(1, static_cast<int>(image.rows * scale + 0.5))),
               0, 0, cv::INTER_AREA);
    image = resized;
  }
  PreparedImage out;
  // Already a JPEG or PNG of an acceptable size: the decode above validated it, and sending the
  // original bytes avoids a second lossy generation (and the encode time).
  if (!resized && (mime == "image/jpeg" || mime == "image/png")) {
    out.bytes = std::string(bytes);
    out.mime_type = mime;
    out.width = image.cols;
    out.height = image.rows;
    return out;
  }
  std::vector<uchar> buffer;
  bool jpeg = mime == "image/jpeg";
  std::vector<int> params = jpeg ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, 90}
                                 : std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, 3};
  if (!cv::imencode(jpeg ? ".jpg" : ".png", image, buffer, params)) {
    return absl::InternalError("re-encoding the observation image failed");
  }
  out.bytes.assign(buffer.begin(), buffer.end());
  out.mime_type = jpeg ? "image/jpeg" : "image/png";
  out.width = image.cols;
  out.height = image.rows;
  return out;
}

}  // namespace

absl::StatusOr<PreparedImage> PrepareImage(absl::string_view bytes, int max_side) {
  // OpenCV reports some corrupt inputs by throwing; turn that into a status at this boundary.
  try {
    return Prepare(bytes, max_side);
  } catch (const cv::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("observation image: ", e.what()));
  }
}

}  // namespace symbolizer::vlm
