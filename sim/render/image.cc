#include "sim/render/image.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "sim/render/strip.h"

namespace symbolizer::sim::render {
namespace {

void PutU32(std::string& out, uint32_t v) {
  out.push_back(static_cast<char>(v >> 24));
  out.push_back(static_cast<char>(v >> 16));
  out.push_back(static_cast<char>(v >> 8));
  out.push_back(static_cast<char>(v));
}

void PutChunk(std::string& out, const char type[4], absl::string_view data) {
  PutU32(out, static_cast<uint32_t>(data.size()));
  const size_t type_at = out.size();
  out.append(type, 4);
  out.append(data.data(), data.size());
  const uLong crc =
      crc32(0L, reinterpret_cast<const Bytef*>(out.data() + type_at), 4 + data.size());
  PutU32(out, static_cast<uint32_t>(crc));
}

// Our own PNG writer: libpng (behind cv::imencode) tries every row filter, which costs about
// 4 ms for a 480x480 image whatever the zlib level. Rendered scenes are mostly flat colour, so
// the "Up" filter on every row plus zlib's run-length strategy gives small files in a fraction
// of that time. Rows are filtered and compressed one at a time into small buffers: on this VM
// page faults of large fresh buffers cost more than the compression itself.
absl::StatusOr<std::string> EncodePng(const cv::Mat& image, int level) {
  const int channels = image.channels();
  const size_t row_bytes = static_cast<size_t>(image.cols) * channels;
  z_stream zs{};
  // Z_RLE only looks one byte back, so a 512-byte window and the smallest hash suffice (and
  // keep zlib's state small).
  if (deflateInit2(&zs, std::clamp(level, 0, 9), Z_DEFLATED, 9, 1, Z_RLE) != Z_OK) {
    return absl::InternalError("zlib initialisation failed");
  }
  std::string compressed;
  std::vector<uchar> previous(row_bytes, 0), current(row_bytes), filtered(row_bytes + 1);
  uchar chunk[16384];
  int rc = Z_OK;
  for (int y = 0; y < image.rows && rc == Z_OK; ++y) {
    const uchar* src = image.ptr<uchar>(y);
    if (channels == 3) {
      for (int x = 0; x < image.cols; ++x) {  // BGR -> RGB
        current[3 * x] = src[3 * x + 2];
        current[3 * x + 1] = src[3 * x + 1];
        current[3 * x + 2] = src[3 * x];
      }
    } else {
      std::copy(src, src + row_bytes, current.begin());
    }
    filtered[0] = 2;  // filter type Up
    for (size_t i = 0; i < row_bytes; ++i) {
      filtered[i + 1] = static_cast<uchar>(current[i] - previous[i]);
    }
    previous.swap(current);
    zs.next_in = filtered.data();
    zs.avail_in = static_cast<uInt>(filtered.size());
    const int flush = y + 1 == image.rows ? Z_FINISH : Z_NO_FLUSH;
    do {
      zs.next_out = chunk;
      zs.avail_out = sizeof(chunk);
      rc = deflate(&zs, flush);
      compressed.append(reinterpret_cast<const char*>(chunk), sizeof(chunk) - zs.avail_out);
    } while (rc == Z_OK && (zs.avail_out == 0 || (flush == Z_FINISH)));
  }
  deflateEnd(&zs);
  if (rc != Z_STREAM_END) return absl::InternalError("zlib compression failed");

  std::string out("\x89PNG\r\n\x1a\n", 8);
  out.reserve(compressed.size() + 64);
  std::string header;
  PutU32(header, static_cast<uint32_t>(image.cols));
  PutU32(header, static_cast<uint32_t>(image.rows));
  header.push_back(8);                      // bit depth
  header.push_back(channels == 3 ? 2 : 0);  // colour type: RGB or grey
  header.append(std::string(3, '\0'));      // deflate, adaptive filtering, no interlace
  PutChunk(out, "IHDR", header);
  PutChunk(out, "IDAT", compressed);
  PutChunk(out, "IEND", "");
  return out;
}

}  // namespace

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
  if (format == ImageFormat::kPng) return EncodePng(image, options.png_compression);
  const std::vector<int> params = {cv::IMWRITE_JPEG_QUALITY,
                                   std::clamp(options.jpeg_quality, 1, 100)};
  std::vector<uchar> buffer;
  bool ok = false;
  try {  // OpenCV reports codec failures by exception; keep them inside this function.
    ok = cv::imencode(".jpg", image, buffer, params);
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
  StripOptions options;
  options.gap = gap;
  options.background = background;
  return FrameStrip(images, options);
}

}  // namespace symbolizer::sim::render
