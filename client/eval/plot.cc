#include "client/eval/plot.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_format.h"
#include "core/image/image_codec.h"
#include "opencv2/core.hpp"
#include "opencv2/imgproc.hpp"

namespace symbolizer::eval {
namespace {

// A colour-blind friendly palette (Okabe-Ito), as BGR.
const cv::Scalar kPalette[] = {{178, 114, 0},  {0, 159, 230},   {115, 158, 0},
                               {66, 228, 240}, {167, 121, 204}, {0, 94, 213},
                               {233, 180, 86}, {0, 0, 0},       {128, 128, 128}};

std::string TickText(double v) {
  if (std::fabs(v) < 1e-9) return "0";  // not "-0" from accumulated steps
  if (std::fabs(v) >= 1000 || (std::fabs(v) < 0.01 && v != 0)) return absl::StrFormat("%.0e", v);
  if (std::fabs(v - std::round(v)) < 1e-9) return absl::StrFormat("%.0f", v);
  return absl::StrFormat("%.2g", v);
}

// About five "nice" ticks between lo and hi.
std::vector<double> NiceTicks(double lo, double hi) {
  const double span = hi - lo;
  const double raw = span / 5;
  const double mag = std::pow(10, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step) * step; t <= hi + step * 1e-6; t += step) ticks.push_back(t);
  return ticks;
}

}  // namespace

absl::StatusOr<std::string> DrawChartPng(const Chart& chart) {
  auto ty = [&](double y) { return chart.log_y ? std::log10(y) : y; };
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  int points = 0;
  for (const Series& s : chart.series) {
    for (const auto& [x, y] : s.points) {
      if (chart.log_y && y <= 0) continue;
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      x_lo = std::min(x_lo, x);
      x_hi = std::max(x_hi, x);
      y_lo = std::min(y_lo, ty(y));
      y_hi = std::max(y_hi, ty(y));
      ++points;
    }
  }
  if (points == 0) return absl::InvalidArgumentError("the chart has no point to draw");
  if (x_hi - x_lo < 1e-12) x_lo -= 0.5, x_hi += 0.5;
  if (y_hi - y_lo < 1e-12) y_lo -= 0.5, y_hi += 0.5;
  const double x_pad = (x_hi - x_lo) * 0.04, y_pad = (y_hi - y_lo) * 0.06;
  x_lo -= x_pad, x_hi += x_pad, y_lo -= y_pad, y_hi += y_pad;

  cv::Mat img(chart.height, chart.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 90, right = 230, top = 50, bottom = 70;
  const cv::Rect area(left, top, chart.width - left - right, chart.height - top - bottom);
  auto px = [&](double x) { return area.x + (x - x_lo) / (x_hi - x_lo) * area.width; };
  auto py = [&](double y) {
    return area.y + area.height - (y - y_lo) / (y_hi - y_lo) * area.height;
  };
  const cv::Scalar ink(40, 40, 40), grid(225, 225, 225);
  const int font = cv::FONT_HERSHEY_SIMPLEX;

  for (double t : NiceTicks(x_lo, x_hi)) {
    const int x = static_cast<int>(std::lround(px(t)));
    cv::line(img, {x, area.y}, {x, area.y + area.height}, grid, 1);
    cv::putText(img, TickText(t), {x - 14, area.y + area.height + 20}, font, 0.45, ink, 1,
                cv::LINE_AA);
  }
  for (double t : NiceTicks(y_lo, y_hi)) {
    const int y = static_cast<int>(std::lround(py(t)));
    cv::line(img, {area.x, y}, {area.x + area.width, y}, grid, 1);
    const std::string label = chart.log_y ? TickText(std::pow(10, t)) : TickText(t);
    cv::putText(img, label, {area.x - 60, y + 5}, font, 0.45, ink, 1, cv::LINE_AA);
  }
  cv::rectangle(img, area, ink, 1);
  cv::putText(img, chart.title, {left, 30}, font, 0.7, ink, 2, cv::LINE_AA);
  cv::putText(img, chart.x_label, {area.x + area.width / 2 - 80, chart.height - 20}, font, 0.55,
              ink, 1, cv::LINE_AA);
  cv::putText(img, chart.y_label + (chart.log_y ? " (log)" : ""), {8, top - 12}, font, 0.5, ink, 1,
              cv::LINE_AA);

  int legend_y = top + 10;
  for (size_t i = 0; i < chart.series.size(); ++i) {
    const Series& s = chart.series[i];
    const cv::Scalar colour = kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))];
    std::vector<std::pair<double, double>> pts;
    for (const auto& p : s.points) {
      if ((chart.log_y && p.second <= 0) || !std::isfinite(p.first) || !std::isfinite(p.second)) {
        continue;
      }
      pts.push_back(p);
    }
    std::sort(pts.begin(), pts.end());
    std::vector<cv::Point> poly;
    for (const auto& [x, y] : pts) {
      poly.emplace_back(static_cast<int>(std::lround(px(x))),
                        static_cast<int>(std::lround(py(ty(y)))));
    }
    if (chart.lines && poly.size() > 1) cv::polylines(img, poly, false, colour, 2, cv::LINE_AA);
    for (const cv::Point& p : poly)
      cv::circle(img, p, chart.lines ? 4 : 5, colour, -1, cv::LINE_AA);
    const int lx = area.x + area.width + 15;
    cv::line(img, {lx, legend_y}, {lx + 25, legend_y}, colour, 3, cv::LINE_AA);
    cv::putText(img, s.name, {lx + 32, legend_y + 5}, font, 0.45, ink, 1, cv::LINE_AA);
    legend_y += 22;
  }
  return image::EncodeImage(img, image::ImageFormat::kPng, {6, 90});
}

}  // namespace symbolizer::eval
