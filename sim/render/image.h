// Image encoding and composition for rendered observations: PNG / JPEG bytes with their MIME
// type, decoding (for tests and tools), and horizontal strips of several frames (plan videos
// as one picture). Encoding is deterministic: the same pixels always give the same bytes.
#ifndef SYMBOLIZER_SIM_RENDER_IMAGE_H_
#define SYMBOLIZER_SIM_RENDER_IMAGE_H_

#include <opencv2/core.hpp>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"

namespace symbolizer::sim::render {

enum class ImageFormat { kPng, kJpeg };

// "png" (also the empty string), "jpeg" or "jpg", case-insensitive. INVALID_ARGUMENT otherwise.
absl::StatusOr<ImageFormat> ParseImageFormat(absl::string_view name);
// "image/png" or "image/jpeg".
absl::string_view MimeType(ImageFormat format);
// The format named by a file name's extension (.png, .jpg, .jpeg); INVALID_ARGUMENT otherwise.
absl::StatusOr<ImageFormat> FormatForPath(absl::string_view path);

struct EncodeOptions {
  // zlib level 0-9. Level 1 is several times faster than the default 3 and, on flat sprite
  // images, barely larger.
  int png_compression = 1;
  int jpeg_quality = 92;
};

// Encodes an 8-bit BGR (or grey) image. INVALID_ARGUMENT for an empty or non-8-bit image,
// INTERNAL when OpenCV fails.
absl::StatusOr<std::string> EncodeImage(const cv::Mat& image, ImageFormat format,
                                        const EncodeOptions& options = {});

// Decodes PNG or JPEG bytes to 8-bit BGR. INVALID_ARGUMENT for bytes OpenCV cannot decode.
absl::StatusOr<cv::Mat> DecodeImage(absl::string_view bytes);

// The images side by side, each scaled to the tallest height (aspect kept), separated by
// `gap` pixels of `background` and framed by the same margin. Empty input gives an empty Mat.
// The one-row case of FrameStrip (strip.h), which also wraps into rows.
cv::Mat HorizontalStrip(absl::Span<const cv::Mat> images, int gap = 8,
                        const cv::Scalar& background = cv::Scalar(255, 255, 255));

}  // namespace symbolizer::sim::render

#endif  // SYMBOLIZER_SIM_RENDER_IMAGE_H_
