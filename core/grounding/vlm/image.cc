#include "core/grounding/vlm/image.h"

#include <algorithm>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "absl/strings/str_cat.h"
#include "core/image/image_codec.h"
#include "core/util/status_macros.h"

namespace symbolizer::vlm {

absl::StatusOr<PreparedImage> PrepareImage(absl::string_view bytes, int max_side,
                                           int64_t max_pixels) {
  const std::string mime = image::SniffMimeType(bytes);
  absl::StatusOr<cv::Mat> decoded = image::DecodeImage(bytes, max_pixels);
  if (!decoded.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("observation image (", bytes.size(), " bytes): ", decoded.status().message()));
  }
  cv::Mat picture = *std::move(decoded);
  const int longest = std::max(picture.cols, picture.rows);
  const bool resize = max_side > 0 && longest > max_side;
  PreparedImage out;
  // Already a JPEG or PNG of an acceptable size: the decode above validated it, and sending the
  // original bytes avoids a second lossy generation (and the encode time).
  if (!resize && (mime == "image/jpeg" || mime == "image/png")) {
    out.bytes = std::string(bytes);
    out.mime_type = mime;
    out.width = picture.cols;
    out.height = picture.rows;
    return out;
  }
  if (resize) {
    const double scale = static_cast<double>(max_side) / longest;
    cv::Mat smaller;
    cv::resize(picture, smaller,
               cv::Size(std::max(1, static_cast<int>(picture.cols * scale + 0.5)),
                        std::max(1, static_cast<int>(picture.rows * scale + 0.5))),
               0, 0, cv::INTER_AREA);
    picture = smaller;
  }
  const image::ImageFormat format =
      mime == "image/jpeg" ? image::ImageFormat::kJpeg : image::ImageFormat::kPng;
  SYM_ASSIGN_OR_RETURN(out.bytes, image::EncodeImage(picture, format, {3, 90}));
  out.mime_type = std::string(image::MimeType(format));
  out.width = picture.cols;
  out.height = picture.rows;
  return out;
}

}  // namespace symbolizer::vlm
