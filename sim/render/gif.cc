#include "sim/render/gif.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "absl/strings/str_cat.h"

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
          const double diff = static_cast<double>(h.sum[c]) / static_cast<double>(h.count) -
                              means[i][c];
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
    while (cut + 1 < box.hi[axis] &&
           left + slice[static_cast<size_t>(cut + 1)] <= box.count / 2) {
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

void PutU16(std::string& out, int v) {
  out.push_back(static_cast<char>(v & 255));
  out.push_back(static_cast<char>((v >> 8) & 255));
}

// GIF's variable-width LZW (codes LSB first, at most 12 bits), packed into sub-blocks of at
// most 255 bytes. The table is an open-addressing hash of (prefix code, next index).
class LzwWriter {
 public:
  LzwWriter(std::string& out, int min_code_size)
      : out_(out), min_code_size_(min_code_size), clear_(1 << min_code_size), eoi_(clear_ + 1) {}

  void Encode(const uint8_t* pixels, size_t n) {
    out_.push_back(static_cast<char>(min_code_size_));
    Reset();
    Write(clear_);
    int current = pixels[0];
    for (size_t i = 1; i < n; ++i) {
      const int next = pixels[i];
      const uint32_t key = static_cast<uint32_t>(current) << 8 | static_cast<uint32_t>(next);
      size_t slot = Slot(key);
      if (codes_[slot] >= 0) {
        current = codes_[slot];
        continue;
      }
      Write(current);
      codes_[slot] = static_cast<int16_t>(++max_code_);
      keys_[slot] = key;
      if (max_code_ >= (1 << code_size_)) ++code_size_;
      if (max_code_ == 4095) {  // table full: start over
        Write(clear_);
        Reset();
      }
      current = next;
    }
    Write(current);
    Write(eoi_);
    if (bit_count_ > 0) PutByte(static_cast<uint8_t>(bits_));
    FlushBlock();
    out_.push_back('\0');  // block terminator
  }

 private:
  static constexpr size_t kSlots = 8192;  // power of two above 4096 codes

  void Reset() {
    std::fill(codes_.begin(), codes_.end(), static_cast<int16_t>(-1));
    code_size_ = min_code_size_ + 1;
    max_code_ = eoi_;
  }
  size_t Slot(uint32_t key) const {
    size_t slot = (key * 2654435761u) >> 19 & (kSlots - 1);
    while (codes_[slot] >= 0 && keys_[slot] != key) slot = (slot + 1) & (kSlots - 1);
    return slot;
  }
  void Write(int code) {
    bits_ |= static_cast<uint32_t>(code) << bit_count_;
    bit_count_ += code_size_;
    while (bit_count_ >= 8) {
      PutByte(static_cast<uint8_t>(bits_ & 255));
      bits_ >>= 8;
      bit_count_ -= 8;
    }
  }
  void PutByte(uint8_t b) {
    block_[block_size_++] = b;
    if (block_size_ == 255) FlushBlock();
  }
  void FlushBlock() {
    if (block_size_ == 0) return;
    out_.push_back(static_cast<char>(block_size_));
    out_.append(reinterpret_cast<const char*>(block_.data()), block_size_);
    block_size_ = 0;
  }

  std::string& out_;
  const int min_code_size_;
  const int clear_;
  const int eoi_;
  int code_size_ = 0;
  int max_code_ = 0;  // the last code assigned
  std::array<int16_t, kSlots> codes_{};
  std::array<uint32_t, kSlots> keys_{};
  uint32_t bits_ = 0;
  int bit_count_ = 0;
  std::array<uint8_t, 255> block_{};
  size_t block_size_ = 0;
};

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

absl::StatusOr<std::string> EncodeGif(absl::Span<const cv::Mat> frames,
                                      const GifOptions& options) {
  if (frames.empty()) return absl::InvalidArgumentError("a GIF needs at least one frame");
  const cv::Size size = frames.front().size();
  if (size.width > 65535 || size.height > 65535) {
    return absl::InvalidArgumentError(absl::StrCat("a GIF cannot be ", size.width, "x",
                                                   size.height, " pixels (65535 at most a side)"));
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

  std::string out("GIF89a");
  PutU16(out, size.width);
  PutU16(out, size.height);
  // Global colour table present, 8 bits per primary, table size 2^(n + 1).
  out.push_back(static_cast<char>(0x80 | 0x70 | (table_bits - 1)));
  out.push_back('\0');  // background colour index
  out.push_back('\0');  // square pixels
  for (int i = 0; i < (1 << table_bits); ++i) {
    const uint32_t rgb = i < static_cast<int>(palette.colors.size())
                             ? palette.colors[static_cast<size_t>(i)]
                             : 0;
    out.push_back(static_cast<char>(rgb >> 16));
    out.push_back(static_cast<char>((rgb >> 8) & 255));
    out.push_back(static_cast<char>(rgb & 255));
  }
  // NETSCAPE2.0 application extension: the loop count.
  out.append("\x21\xFF\x0BNETSCAPE2.0\x03\x01", 16);
  PutU16(out, std::clamp(options.loop_count, 0, 65535));
  out.push_back('\0');

  const int delay_cs = std::clamp((std::max(options.delay_ms, 0) + 5) / 10, 0, 65535);
  std::vector<uint8_t> previous;
  std::vector<uint8_t> rect_pixels;
  for (const cv::Mat& frame : bgr) {
    std::vector<uint8_t> indexed = Indexed(frame, palette);
    const cv::Rect rect = previous.empty() ? cv::Rect(0, 0, size.width, size.height)
                                           : ChangedRect(previous, indexed, size.width,
                                                         size.height);
    // Graphic control: "do not dispose", so each frame paints over the one before.
    out.append("\x21\xF9\x04", 3);
    out.push_back(static_cast<char>(1 << 2));
    PutU16(out, delay_cs);
    out.push_back('\0');  // transparent index (unused)
    out.push_back('\0');
    // Image descriptor, no local colour table, not interlaced.
    out.push_back('\x2C');
    PutU16(out, rect.x);
    PutU16(out, rect.y);
    PutU16(out, rect.width);
    PutU16(out, rect.height);
    out.push_back('\0');
    rect_pixels.clear();
    for (int y = rect.y; y < rect.y + rect.height; ++y) {
      const uint8_t* row = indexed.data() + static_cast<size_t>(y) * size.width;
      rect_pixels.insert(rect_pixels.end(), row + rect.x, row + rect.x + rect.width);
    }
    LzwWriter(out, std::max(2, table_bits)).Encode(rect_pixels.data(), rect_pixels.size());
    previous = std::move(indexed);
  }
  out.push_back('\x3B');  // trailer
  return out;
}

}  // namespace symbolizer::sim::render
