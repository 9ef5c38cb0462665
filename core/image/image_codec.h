// Image files in memory: PNG and JPEG encoding, and decoding of the formats observations arrive
// in (PNG, JPEG, WebP, GIF), straight on libpng, libjpeg-turbo, libwebp and giflib. OpenCV's
// codec module is not used: its Debian package pulls in GDAL and a dozen science formats, which
// tripled the service image. Encoding is deterministic: the same pixels always give the same
// bytes.
#ifndef SYMBOLIZER_CORE_IMAGE_IMAGE_CODEC_H_
#define SYMBOLIZER_CORE_IMAGE_IMAGE_CODEC_H_

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/image/image_limits.h"

namespace symbolizer::image {

enum class ImageFormat { kPng, kJpeg };

// "png" (also the empty string), "jpeg" or "jpg", case-insensitive. INVALID_ARGUMENT otherwise.
absl::StatusOr<ImageFormat> ParseImageFormat(absl::string_view name);
// "image/png" or "image/jpeg".
absl::string_view MimeType(ImageFormat format);
// The format named by a file name's extension (.png, .jpg, .jpeg); INVALID_ARGUMENT otherwise.
absl::StatusOr<ImageFormat> FormatForPath(absl::string_view path);

// The MIME type the magic bytes say ("image/jpeg", "image/png", "image/webp", "image/gif",
// "image/bmp"), or empty.
std::string SniffMimeType(absl::string_view bytes);

struct EncodeOptions {
  // zlib level 0-9. Level 1 is several times faster than the default 3 and, on flat sprite
  // images, barely larger.
  int png_compression = 1;
  int jpeg_quality = 92;  // 1-100
};

// Encodes an 8-bit BGR (or grey) image. INVALID_ARGUMENT for an empty or non-8-bit image,
// INTERNAL when the codec fails.
absl::StatusOr<std::string> EncodeImage(const cv::Mat& image, ImageFormat format,
                                        const EncodeOptions& options = {});

// Decodes PNG, JPEG, WebP or GIF (its first frame) bytes to 8-bit BGR; transparent pixels are
// composed on white. INVALID_ARGUMENT, saying why, for anything else, for corrupt bytes, and for
// a header that declares more than `max_pixels` (refused before anything is allocated).
absl::StatusOr<cv::Mat> DecodeImage(absl::string_view bytes, int64_t max_pixels = kMaxImagePixels);

}  // namespace symbolizer::image

#endif  // SYMBOLIZER_CORE_IMAGE_IMAGE_CODEC_H_
