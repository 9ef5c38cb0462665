#include "core/image/image_codec.h"

#include <gif_lib.h>
#include <jpeglib.h>
#include <png.h>
#include <webp/decode.h>
#include <zlib.h>

#include <algorithm>
#include <csetjmp>
#include <cstdint>
#include <cstring>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace symbolizer::image {
namespace {

// Larger pictures than `max_pixels` are refused before their pixels are allocated: a few bytes
// of header can declare gigapixels (a decompression bomb).
absl::Status CheckSize(const char* format, int64_t width, int64_t height, int64_t max_pixels) {
  if (width <= 0 || height <= 0) {
    return absl::InvalidArgumentError(absl::StrCat(format, " image has no pixels"));
  }
  if (width * height > max_pixels) {
    return absl::InvalidArgumentError(absl::StrCat(format, " image of ", width, "x", height,
                                                   " pixels is larger than the limit of ",
                                                   max_pixels, " pixels"));
  }
  return absl::OkStatus();
}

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

// Our own PNG writer: libpng tries every row filter, which costs about 4 ms for a 480x480 image
// whatever the zlib level. Rendered scenes are mostly flat colour, so the "Up" filter on every
// row plus zlib's run-length strategy gives small files in a fraction of that time. Rows are
// filtered and compressed one at a time into small buffers: on this VM page faults of large
// fresh buffers cost more than the compression itself.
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

// libjpeg reports errors through a callback that must not return: it jumps back to the call
// that set `jump`, carrying the library's message. No object with a destructor may be created
// between the setjmp and the end of the libjpeg calls it guards.
struct JpegErrors {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void OnJpegError(j_common_ptr info) {
  JpegErrors* errors = reinterpret_cast<JpegErrors*>(info->err);
  (*info->err->format_message)(info, errors->message);
  std::longjmp(errors->jump, 1);
}

void IgnoreJpegMessage(j_common_ptr, int) {}

absl::StatusOr<std::string> EncodeJpeg(const cv::Mat& image, int quality) {
  jpeg_compress_struct info{};
  JpegErrors errors{};
  info.err = jpeg_std_error(&errors.manager);
  errors.manager.error_exit = OnJpegError;
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  if (setjmp(errors.jump)) {
    jpeg_destroy_compress(&info);
    free(buffer);
    return absl::InternalError(absl::StrCat("JPEG encoding failed: ", errors.message));
  }
  jpeg_create_compress(&info);
  jpeg_mem_dest(&info, &buffer, &size);
  info.image_width = static_cast<JDIMENSION>(image.cols);
  info.image_height = static_cast<JDIMENSION>(image.rows);
  info.input_components = image.channels();
  info.in_color_space = image.channels() == 3 ? JCS_EXT_BGR : JCS_GRAYSCALE;
  jpeg_set_defaults(&info);
  jpeg_set_quality(&info, std::clamp(quality, 1, 100), TRUE);
  jpeg_start_compress(&info, TRUE);
  while (info.next_scanline < info.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(image.ptr<uchar>(static_cast<int>(info.next_scanline)));
    jpeg_write_scanlines(&info, &row, 1);
  }
  jpeg_finish_compress(&info);
  jpeg_destroy_compress(&info);
  std::string out(reinterpret_cast<const char*>(buffer), size);
  free(buffer);
  return out;
}

absl::StatusOr<cv::Mat> DecodePng(absl::string_view bytes, int64_t max_pixels) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size())) {
    return absl::InvalidArgumentError(absl::StrCat("cannot decode PNG image: ", png.message));
  }
  if (absl::Status size = CheckSize("PNG", png.width, png.height, max_pixels); !size.ok()) {
    png_image_free(&png);
    return size;
  }
  png.format = PNG_FORMAT_BGR;
  // Transparent pixels are composed onto what the buffer holds: white.
  cv::Mat image(static_cast<int>(png.height), static_cast<int>(png.width), CV_8UC3,
                cv::Scalar(255, 255, 255));
  if (!png_image_finish_read(&png, nullptr, image.data, static_cast<png_int_32>(image.step),
                             nullptr)) {
    std::string message = png.message;
    png_image_free(&png);
    return absl::InvalidArgumentError(absl::StrCat("cannot decode PNG image: ", message));
  }
  return image;
}

// Adobe's CMYK JPEGs store the inks inverted: with c, m, y, k = 255 for no ink, the colour is
// c * k / 255 per channel.
void CmykToBgr(const uchar* cmyk, uchar* bgr, int width) {
  for (int x = 0; x < width; ++x, cmyk += 4, bgr += 3) {
    const int k = cmyk[3];
    bgr[0] = static_cast<uchar>(cmyk[2] * k / 255);
    bgr[1] = static_cast<uchar>(cmyk[1] * k / 255);
    bgr[2] = static_cast<uchar>(cmyk[0] * k / 255);
  }
}

absl::StatusOr<cv::Mat> DecodeJpeg(absl::string_view bytes, int64_t max_pixels) {
  jpeg_decompress_struct info{};
  JpegErrors errors{};
  info.err = jpeg_std_error(&errors.manager);
  errors.manager.error_exit = OnJpegError;
  errors.manager.emit_message = IgnoreJpegMessage;  // warnings (e.g. extraneous bytes): go on
  cv::Mat image;
  std::vector<uchar> cmyk_row;
  if (setjmp(errors.jump)) {
    jpeg_destroy_decompress(&info);
    return absl::InvalidArgumentError(absl::StrCat("cannot decode JPEG image: ", errors.message));
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
  jpeg_read_header(&info, TRUE);
  if (absl::Status size = CheckSize("JPEG", info.image_width, info.image_height, max_pixels);
      !size.ok()) {
    jpeg_destroy_decompress(&info);
    return size;
  }
  const bool cmyk = info.jpeg_color_space == JCS_CMYK || info.jpeg_color_space == JCS_YCCK;
  info.out_color_space = cmyk ? JCS_CMYK : JCS_EXT_BGR;
  jpeg_start_decompress(&info);
  image.create(static_cast<int>(info.output_height), static_cast<int>(info.output_width), CV_8UC3);
  if (cmyk) cmyk_row.resize(static_cast<size_t>(info.output_width) * 4);
  while (info.output_scanline < info.output_height) {
    uchar* row = image.ptr<uchar>(static_cast<int>(info.output_scanline));
    JSAMPROW target = cmyk ? cmyk_row.data() : row;
    jpeg_read_scanlines(&info, &target, 1);
    if (cmyk) CmykToBgr(cmyk_row.data(), row, image.cols);
  }
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  return image;
}

absl::StatusOr<cv::Mat> DecodeWebp(absl::string_view bytes, int64_t max_pixels) {
  const auto* data = reinterpret_cast<const uint8_t*>(bytes.data());
  int width = 0, height = 0;
  if (!WebPGetInfo(data, bytes.size(), &width, &height)) {
    return absl::InvalidArgumentError("cannot decode WebP image: bad header");
  }
  if (absl::Status size = CheckSize("WebP", width, height, max_pixels); !size.ok()) return size;
  cv::Mat image(height, width, CV_8UC3);
  if (WebPDecodeBGRInto(data, bytes.size(), image.data, image.step * image.rows,
                        static_cast<int>(image.step)) == nullptr) {
    return absl::InvalidArgumentError("cannot decode WebP image: corrupt data");
  }
  return image;
}

struct GifSource {
  absl::string_view bytes;
  size_t at = 0;
};

int ReadGif(GifFileType* gif, GifByteType* out, int wanted) {
  auto* source = static_cast<GifSource*>(gif->UserData);
  const size_t n = std::min(static_cast<size_t>(wanted), source->bytes.size() - source->at);
  std::memcpy(out, source->bytes.data() + source->at, n);
  source->at += n;
  return static_cast<int>(n);
}

absl::Status GifError(int code) {
  const char* message = GifErrorString(code);
  return absl::InvalidArgumentError(
      absl::StrCat("cannot decode GIF image: ", message != nullptr ? message : "corrupt data"));
}

// The first frame, drawn where the frame says on the logical screen; what it leaves
// uncovered, and its transparent pixels, are white. Read record by record, not slurped, so a
// frame's size is checked before its pixels are allocated and later frames are never read.
absl::StatusOr<cv::Mat> DecodeGif(absl::string_view bytes, int64_t max_pixels) {
  GifSource source{bytes};
  int error = 0;
  GifFileType* gif = DGifOpen(&source, ReadGif, &error);
  if (gif == nullptr) return GifError(error);
  struct Closer {
    GifFileType* gif;
    ~Closer() { DGifCloseFile(gif, nullptr); }
  } closer{gif};
  if (absl::Status size = CheckSize("GIF", gif->SWidth, gif->SHeight, max_pixels); !size.ok())
    return size;
  int transparent = NO_TRANSPARENT_COLOR;
  GifRecordType type = UNDEFINED_RECORD_TYPE;
  do {
    if (DGifGetRecordType(gif, &type) == GIF_ERROR) return GifError(gif->Error);
    if (type == EXTENSION_RECORD_TYPE) {
      int code = 0;
      GifByteType* block = nullptr;
      if (DGifGetExtension(gif, &code, &block) == GIF_ERROR) return GifError(gif->Error);
      GraphicsControlBlock control;
      if (code == GRAPHICS_EXT_FUNC_CODE && block != nullptr &&
          DGifExtensionToGCB(block[0], block + 1, &control) == GIF_OK) {
        transparent = control.TransparentColor;
      }
      while (block != nullptr) {
        if (DGifGetExtensionNext(gif, &block) == GIF_ERROR) return GifError(gif->Error);
      }
    } else if (type == IMAGE_DESC_RECORD_TYPE) {
      if (DGifGetImageDesc(gif) == GIF_ERROR) return GifError(gif->Error);
      const GifImageDesc& frame = gif->Image;
      if (absl::Status size = CheckSize("GIF frame", frame.Width, frame.Height, max_pixels);
          !size.ok()) {
        return size;
      }
      const ColorMapObject* colors = frame.ColorMap != nullptr ? frame.ColorMap : gif->SColorMap;
      if (colors == nullptr) return absl::InvalidArgumentError("GIF image has no colour table");
      cv::Mat image(gif->SHeight, gif->SWidth, CV_8UC3, cv::Scalar(255, 255, 255));
      std::vector<GifPixelType> line(static_cast<size_t>(frame.Width));
      // Interlaced frames store every 8th row from 0, every 8th from 4, every 4th from 2, then
      // every 2nd from 1.
      const int passes[4][2] = {{0, 8}, {4, 8}, {2, 4}, {1, 2}};
      for (int pass = 0; pass < (frame.Interlace ? 4 : 1); ++pass) {
        const int first = frame.Interlace ? passes[pass][0] : 0;
        const int step = frame.Interlace ? passes[pass][1] : 1;
        for (int y = first; y < frame.Height; y += step) {
          if (DGifGetLine(gif, line.data(), frame.Width) == GIF_ERROR) {
            return GifError(gif->Error);
          }
          const int row = frame.Top + y;
          if (row < 0 || row >= image.rows) continue;
          for (int x = 0; x < frame.Width; ++x) {
            const int col = frame.Left + x;
            const int index = line[x];
            if (col < 0 || col >= image.cols || index == transparent ||
                index >= colors->ColorCount) {
              continue;
            }
            const GifColorType& c = colors->Colors[index];
            image.at<cv::Vec3b>(row, col) = cv::Vec3b(c.Blue, c.Green, c.Red);
          }
        }
      }
      return image;
    }
  } while (type != TERMINATE_RECORD_TYPE);
  return absl::InvalidArgumentError("cannot decode GIF image: it holds no frame");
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

std::string SniffMimeType(absl::string_view b) {
  if (absl::StartsWith(b, "\xFF\xD8\xFF")) return "image/jpeg";
  if (absl::StartsWith(b, "\x89PNG\r\n\x1A\n")) return "image/png";
  if (b.size() >= 12 && absl::StartsWith(b, "RIFF") && b.substr(8, 4) == "WEBP") {
    return "image/webp";
  }
  if (absl::StartsWith(b, "GIF87a") || absl::StartsWith(b, "GIF89a")) return "image/gif";
  if (absl::StartsWith(b, "BM")) return "image/bmp";
  return "";
}

absl::StatusOr<std::string> EncodeImage(const cv::Mat& image, ImageFormat format,
                                        const EncodeOptions& options) {
  if (image.empty()) return absl::InvalidArgumentError("cannot encode an empty image");
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    return absl::InvalidArgumentError("only 8-bit grey or BGR images can be encoded");
  }
  if (format == ImageFormat::kPng) return EncodePng(image, options.png_compression);
  return EncodeJpeg(image, options.jpeg_quality);
}

absl::StatusOr<cv::Mat> DecodeImage(absl::string_view bytes, int64_t max_pixels) {
  if (bytes.empty()) return absl::InvalidArgumentError("no image bytes to decode");
  const std::string mime = SniffMimeType(bytes);
  if (mime == "image/png") return DecodePng(bytes, max_pixels);
  if (mime == "image/jpeg") return DecodeJpeg(bytes, max_pixels);
  if (mime == "image/webp") return DecodeWebp(bytes, max_pixels);
  if (mime == "image/gif") return DecodeGif(bytes, max_pixels);
  return absl::InvalidArgumentError(
      absl::StrCat("cannot decode image (", mime.empty() ? "unknown format" : mime, ", ",
                   bytes.size(), " bytes): send PNG, JPEG, WebP or GIF"));
}

}  // namespace symbolizer::image
