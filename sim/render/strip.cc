#include "sim/render/strip.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace symbolizer::sim::render {

cv::Mat FrameStrip(absl::Span<const cv::Mat> frames, const StripOptions& options) {
  const int gap = std::max(options.gap, 0);
  int height = 0;
  for (const cv::Mat& m : frames) height = std::max(height, m.rows);
  if (height == 0) return cv::Mat();
  std::vector<cv::Mat> scaled;
  for (const cv::Mat& m : frames) {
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
      const int w = std::max(
          1, static_cast<int>(std::lround(static_cast<double>(bgr.cols) * height / bgr.rows)));
      cv::Mat resized;
      cv::resize(bgr, resized, cv::Size(w, height), 0, 0, cv::INTER_AREA);
      bgr = resized;
    }
    scaled.push_back(bgr);
  }
  const int n = static_cast<int>(scaled.size());
  const int columns = options.columns > 0 ? std::min(options.columns, n) : n;
  const int rows = (n + columns - 1) / columns;
  std::vector<int> column_width(static_cast<size_t>(columns), 0);
  for (int i = 0; i < n; ++i) {
    int& w = column_width[static_cast<size_t>(i % columns)];
    w = std::max(w, scaled[static_cast<size_t>(i)].cols);
  }
  int width = gap;
  for (int w : column_width) width += w + gap;
  cv::Mat strip(rows * (height + gap) + gap, width, CV_8UC3, options.background);
  int x = gap;
  for (int i = 0; i < n; ++i) {
    const int column = i % columns;
    if (column == 0) x = gap;
    const cv::Mat& m = scaled[static_cast<size_t>(i)];
    const int cell = column_width[static_cast<size_t>(column)];
    const int y = gap + (i / columns) * (height + gap);
    m.copyTo(strip(cv::Rect(x + (cell - m.cols) / 2, y, m.cols, m.rows)));
    x += cell + gap;
  }
  return strip;
}

}  // namespace symbolizer::sim::render
