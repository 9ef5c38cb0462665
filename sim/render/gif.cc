#include "sim/render/gif.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gif_lib.h"

namespace symbolizer::sim::render {
namespace {

constexpr int kMaxColors = 256;

// Colours as 0xRRGGBB.
uint32_t Key(const uchar* bgr) {
  return (static_cast<uint32_t>(bgr[2]) << 16) | (static_cast<uint32_t>(bgr[1]) << 8) | bgr[0];
}
// The 15-bit histogram bin of a colour: 5 bits per channel.
int Bin(uint32_t rgb) {
  return static_cast<int>(((rgb >> 19) & 31) << 10 | ((rgb >> 11) & 31) << 5 | ((rgb >> 3) & 31));
}

struct Palette {
  std::vector<uint32_t> colors;  // 0xRRGGBB
  // Exact palettes: colour -> index. Quantised palettes: histogram bin -> index.
  std::unordered_map<uint32_t, uint8_t> exact;
  std::vector<uint8_t> by_bin;
  uint8_t Index(uint32_t rgb) const {
    return by_bin.empty() ? exact.at(rgb) : by_bin[static_cast<size_t>(Bin(rgb))];
  }
};

// Median cut over the 5-bit histogram (Heckbert): split the most populous box along its longest
// side at the weighted median until there are 256 boxes; each box's colour is the mean of the
// exact colours that fell into it.
class MedianCut {
 public:
  struct Bin {
    uint64_t count = 0;
    uint64_t sum[3] = {0, 0, 0};  // r, g, b
  };
  explicit MedianCut(const std::vector<Bin>& bins) : bins_(bins) {}

  Palette Run() {
    std::vector<Box> boxes;
    Box all;
    all.lo = {0, 0, 0};
    all.hi = {31, 31, 31};
    Shrink(all);
    boxes.push_back(all);
    while (boxes.size() < kMaxColors) {
      int best = -1;
      for (size_t i = 0; i < boxes.size(); ++i) {
        const Box& b = boxes[i];
        const bool splittable = b.hi[0] > b.lo[0] || b.hi[1] > b.lo[1] || b.hi[2] > b.lo[2];
        if (splittable && (best < 0 || b.count > boxes[static_cast<size_t>(best)].count)) {
          best = static_cast<int>(i);
        }
      }
      if (best < 0) break;
      Box right;
      Split(boxes[static_cast<size_t>(best)], right);
      boxes.push_back(right);
    }
    Palette palette;
    std::vector<std::array<double, 3>> means;
    for (const Box& b : boxes) {
      uint64_t sum[3] = {0, 0, 0};
      ForEach(b, [&](int bin) {
        for (int c = 0; c < 3; ++c) sum[c] += bins_[static_cast<size_t>(bin)].sum[c];
      });
      std::array<double, 3> mean{};
      uint32_t rgb = 0;
      for (int c = 0; c < 3; ++c) {
        mean[static_cast<size_t>(c)] = static_cast<double>(sum[c]) / static_cast<double>(b.count);
        rgb = rgb << 8 | static_cast<uint32_t>(std::clamp(
                             static_cast<int>(mean[static_cast<size_t>(c)] + 0.5), 0, 255));
      }
      means.push_back(mean);
      palette.colors.push_back(rgb);
    }
    // Every used bin maps to the palette colour nearest its own mean colour.
    palette.by_bin.assign(bins_.size(), 0);
    for (size_t bin = 0; bin < bins_.size(); ++bin) {
      const Bin& h = bins_[bin];
      if (h.count == 0) continue;
      double best_distance = -1;
      for (size_t i = 0; i < means.size(); ++i) {
        double d = 0;
        for (size_t c = 0; c < 3; ++c) {
          const double diff =
              static_cast<double>(h.sum[c]) / static_cast<double>(h.count) - means[i][c];
          d += diff * diff;
        }
        if (best_distance < 0 || d < best_distance) {
          best_distance = d;
          palette.by_bin[bin] = static_cast<uint8_t>(i);
        }
      }
    }
    return palette;
  }

 private:
  struct Box {
    std::array<int, 3> lo, hi;  // inclusive, 5-bit r, g, b
    uint64_t count = 0;
  };
  static int Index(int r, int g, int b) { return r << 10 | g << 5 | b; }

  template <typename F>
  void ForEach(const Box& b, F&& f) const {
    for (int r = b.lo[0]; r <= b.hi[0]; ++r)
      for (int g = b.lo[1]; g <= b.hi[1]; ++g)
        for (int bl = b.lo[2]; bl <= b.hi[2]; ++bl) {
          const int i = Index(r, g, bl);
          if (bins_[static_cast<size_t>(i)].count > 0) f(i);
        }
  }
  // Tightens the box around its non-empty bins and counts its pixels.
  void Shrink(Box& b) const {
    std::array<int, 3> lo = {31, 31, 31}, hi = {0, 0, 0};
    uint64_t count = 0;
    ForEach(b, [&](int i) {
      const std::array<int, 3> at = {i >> 10, (i >> 5) & 31, i & 31};
      for (size_t c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], at[c]);
        hi[c] = std::max(hi[c], at[c]);
      }
      count += bins_[static_cast<size_t>(i)].count;
    });
    b.lo = lo;
    b.hi = hi;
    b.count = count;
  }
  // Splits `box` (which has a side longer than one bin) into itself and `right`.
  void Split(Box& box, Box& right) const {
    size_t axis = 0;
    for (size_t c = 1; c < 3; ++c) {
      if (box.hi[c] - box.lo[c] > box.hi[axis] - box.lo[axis]) axis = c;
    }
    std::vector<uint64_t> slice(32, 0);
    ForEach(box, [&](int i) {
      const std::array<int, 3> at = {i >> 10, (i >> 5) & 31, i & 31};
      slice[static_cast<size_t>(at[axis])] += bins_[static_cast<size_t>(i)].count;
    });
    // The last slice that keeps the left part at most half, but never an empty side.
    int cut = box.lo[axis];
    uint64_t left = slice[static_cast<size_t>(cut)];
    while (cut + 1 < box.hi[axis] && left + slice[static_cast<size_t>(cut + 1)] <= box.count / 2) {
      ++cut;
      left += slice[static_cast<size_t>(cut)];
    }
    right = box;
    box.hi[axis] = cut;
    right.lo[axis] = cut + 1;
    Shrink(box);
    Shrink(right);
  }

  const std::vector<Bin>& bins_;
};

Palette ChoosePalette(absl::Span<const cv::Mat> frames) {
  std::vector<MedianCut::Bin> bins(1 << 15);
  std::unordered_set<uint32_t> distinct;
  for (const cv::Mat& f : frames) {
    for (int y = 0; y < f.rows; ++y) {
      const uchar* row = f.ptr<uchar>(y);
      uint32_t previous = 0xFFFFFFFF;
      for (int x = 0; x < f.cols; ++x) {
        const uint32_t rgb = Key(row + 3 * x);
        MedianCut::Bin& bin = bins[static_cast<size_t>(Bin(rgb))];
        ++bin.count;
        bin.sum[0] += rgb >> 16;
        bin.sum[1] += (rgb >> 8) & 255;
        bin.sum[2] += rgb & 255;
        if (rgb != previous && distinct.size() <= kMaxColors) distinct.insert(rgb);
        previous = rgb;
      }
    }
  }
  if (distinct.size() > kMaxColors) return MedianCut(bins).Run();
  Palette palette;
  palette.colors.assign(distinct.begin(), distinct.end());
  std::sort(palette.colors.begin(), palette.colors.end());  // bytes independent of hashing
  for (size_t i = 0; i < palette.colors.size(); ++i) {
    palette.exact[palette.colors[i]] = static_cast<uint8_t>(i);
  }
  return palette;
}

std::vector<uint8_t> Indexed(const cv::Mat& frame, const Palette& palette) {
  std::vector<uint8_t> out(static_cast<size_t>(frame.rows) * static_cast<size_t>(frame.cols));
  size_t at = 0;
  for (int y = 0; y < frame.rows; ++y) {
    const uchar* row = frame.ptr<uchar>(y);
    uint32_t previous = 0xFFFFFFFF;
    uint8_t index = 0;
    for (int x = 0; x < frame.cols; ++x) {
      const uint32_t rgb = Key(row + 3 * x);
      if (rgb != previous) index = palette.Index(rgb);
      previous = rgb;
      out[at++] = index;
    }
  }
  return out;
}

int WriteToString(GifFileType* gif, const GifByteType* bytes, int n) {
  static_cast<std::string*>(gif->UserData)->append(reinterpret_cast<const char*>(bytes), n);
  return n;
}

absl::Status GifError(absl::string_view what, int error) {
  return absl::InternalError(absl::StrCat("giflib: ", what, ": ", GifErrorString(error)));
}

// The smallest rectangle where `a` and `b` differ; a 1x1 rectangle when they are equal (a GIF
// frame needs at least one pixel).
cv::Rect ChangedRect(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b, int width,
                     int height) {
  int x0 = width, y0 = height, x1 = -1, y1 = -1;
  for (int y = 0; y < height; ++y) {
    const size_t row = static_cast<size_t>(y) * static_cast<size_t>(width);
    for (int x = 0; x < width; ++x) {
      if (a[row + static_cast<size_t>(x)] != b[row + static_cast<size_t>(x)]) {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
    }
  }
  if (x1 < 0) return cv::Rect(0, 0, 1, 1);
  return cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
}

}  // namespace

absl::StatusOr<std::string> EncodeGif(absl::Span<const cv::Mat> frames, const GifOptions& options) {
  if (frames.empty()) return absl::InvalidArgumentError("a GIF needs at least one frame");
  const cv::Size size = frames.front().size();
  if (size.width > 65535 || size.height > 65535) {
    return absl::InvalidArgumentError(absl::StrCat("a GIF cannot be ", size.width, "x", size.height,
                                                   " pixels (65535 at most a side)"));
  }
  std::vector<cv::Mat> bgr;
  for (size_t i = 0; i < frames.size(); ++i) {
    const cv::Mat& f = frames[i];
    if (f.empty() || f.depth() != CV_8U || (f.channels() != 1 && f.channels() != 3)) {
      return absl::InvalidArgumentError(
          absl::StrCat("GIF frame ", i, " is not an 8-bit grey or BGR image"));
    }
    if (f.size() != size) {
      return absl::InvalidArgumentError(absl::StrCat("GIF frame ", i, " is ", f.cols, "x", f.rows,
                                                     ", not ", size.width, "x", size.height,
                                                     " like the first"));
    }
    cv::Mat m;
    if (f.channels() == 1) {
      cv::cvtColor(f, m, cv::COLOR_GRAY2BGR);
    } else {
      m = f;
    }
    bgr.push_back(m);
  }

  const Palette palette = ChoosePalette(bgr);
  int table_bits = 1;  // the colour table holds 2^table_bits entries
  while ((1 << table_bits) < static_cast<int>(palette.colors.size())) ++table_bits;
  std::vector<GifColorType> table(size_t{1} << table_bits, GifColorType{0, 0, 0});
  for (size_t i = 0; i < palette.colors.size(); ++i) {
    const uint32_t rgb = palette.colors[i];
    table[i] = GifColorType{static_cast<GifByteType>(rgb >> 16),
                            static_cast<GifByteType>((rgb >> 8) & 255),
                            static_cast<GifByteType>(rgb & 255)};
  }

  std::string out;
  int error = 0;
  GifFileType* gif = EGifOpen(&out, WriteToString, &error);
  if (gif == nullptr) return GifError("open", error);
  // Closes `gif` on every path; the error of a failed step wins over the close's.
  auto finish = [&](absl::Status status) -> absl::StatusOr<std::string> {
    int close_error = 0;
    if (EGifCloseFile(gif, &close_error) != GIF_OK && status.ok()) {
      status = GifError("close", close_error);
    }
    if (!status.ok()) return status;
    return std::move(out);
  };
  EGifSetGifVersion(gif, true);
  ColorMapObject* map = GifMakeMapObject(static_cast<int>(table.size()), table.data());
  const bool screen_ok = EGifPutScreenDesc(gif, size.width, size.height, 8, 0, map) == GIF_OK;
  GifFreeMapObject(map);
  if (!screen_ok) return finish(GifError("screen", gif->Error));
  // NETSCAPE2.0 application extension: the loop count.
  const int loops = std::clamp(options.loop_count, 0, 65535);
  const GifByteType loop_block[3] = {1, static_cast<GifByteType>(loops & 255),
                                     static_cast<GifByteType>(loops >> 8)};
  if (EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE) != GIF_OK ||
      EGifPutExtensionBlock(gif, 11, "NETSCAPE2.0") != GIF_OK ||
      EGifPutExtensionBlock(gif, 3, loop_block) != GIF_OK ||
      EGifPutExtensionTrailer(gif) != GIF_OK) {
    return finish(GifError("loop extension", gif->Error));
  }

  // "Do not dispose": each frame paints over the one before, so after the first frame only
  // the rectangle that changed is stored.
  GraphicsControlBlock control;
  control.DisposalMode = DISPOSE_DO_NOT;
  control.UserInputFlag = false;
  control.DelayTime = std::clamp((std::max(options.delay_ms, 0) + 5) / 10, 0, 65535);
  control.TransparentColor = NO_TRANSPARENT_COLOR;
  GifByteType control_bytes[4];
  const size_t control_size = EGifGCBToExtension(&control, control_bytes);
  std::vector<uint8_t> previous;
  for (const cv::Mat& frame : bgr) {
    std::vector<uint8_t> indexed = Indexed(frame, palette);
    const cv::Rect rect = previous.empty()
                              ? cv::Rect(0, 0, size.width, size.height)
                              : ChangedRect(previous, indexed, size.width, size.height);
    if (EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, static_cast<int>(control_size),
                         control_bytes) != GIF_OK ||
        EGifPutImageDesc(gif, rect.x, rect.y, rect.width, rect.height, false, nullptr) != GIF_OK) {
      return finish(GifError("frame", gif->Error));
    }
    for (int y = rect.y; y < rect.y + rect.height; ++y) {
      uint8_t* row = indexed.data() + static_cast<size_t>(y) * static_cast<size_t>(size.width);
      if (EGifPutLine(gif, row + rect.x, rect.width) != GIF_OK) {
        return finish(GifError("pixels", gif->Error));
      }
    }
    previous = std::move(indexed);
  }
  return finish(absl::OkStatus());
}

}  // namespace symbolizer::sim::render
