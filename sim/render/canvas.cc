#include "sim/render/canvas.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

namespace symbolizer::sim::render {
namespace {

// OpenCV draws with fixed-point coordinates when given a shift; 4 bits = 1/16 pixel.
constexpr int kShift = 4;
constexpr double kSub = 1 << kShift;

cv::Point Fixed(const cv::Point2d& p) {
  return cv::Point(static_cast<int>(std::lround(p.x * kSub)),
                   static_cast<int>(std::lround(p.y * kSub)));
}

int Thickness(double px) { return std::max(1, static_cast<int>(std::lround(px))); }

}  // namespace

UnitCanvas::UnitCanvas(int width_px, int height_px, double x_min, double x_max, double y_min,
                       double y_max, const cv::Scalar& background)
    : image_(std::max(height_px, 1), std::max(width_px, 1), CV_8UC3, background),
      x_min_(x_min),
      y_min_(y_min) {
  const double w_units = std::max(x_max - x_min, 1e-9);
  const double h_units = std::max(y_max - y_min, 1e-9);
  scale_ = std::min(image_.cols / w_units, image_.rows / h_units);
  offset_x_ = (image_.cols - scale_ * w_units) / 2;
  offset_y_ = (image_.rows - scale_ * h_units) / 2;
}

cv::Point2d UnitCanvas::ToPixel(double x, double y) const {
  return cv::Point2d(offset_x_ + (x - x_min_) * scale_,
                     image_.rows - offset_y_ - (y - y_min_) * scale_);
}

void UnitCanvas::FillRect(double x, double y, double w, double h, const cv::Scalar& fill,
                          const cv::Scalar& edge, double edge_px) {
  if (w <= 0 || h <= 0) return;
  const cv::Point top_left = Fixed(ToPixel(x, y + h));
  const cv::Point bottom_right = Fixed(ToPixel(x + w, y));
  cv::rectangle(image_, top_left, bottom_right, fill, cv::FILLED, cv::LINE_AA, kShift);
  if (edge_px > 0) {
    cv::rectangle(image_, top_left, bottom_right, edge, Thickness(edge_px), cv::LINE_AA, kShift);
  }
}

void UnitCanvas::FillPolygon(const cv::Point2d* points, int n, const cv::Scalar& fill,
                             const cv::Scalar& edge, double edge_px) {
  if (n < 3) return;
  std::vector<cv::Point> pts;
  pts.reserve(n);
  for (int i = 0; i < n; ++i) pts.push_back(Fixed(ToPixel(points[i].x, points[i].y)));
  cv::fillConvexPoly(image_, pts, fill, cv::LINE_AA, kShift);
  if (edge_px > 0) {
    const std::vector<std::vector<cv::Point>> contours{pts};
    cv::polylines(image_, contours, true, edge, Thickness(edge_px), cv::LINE_AA, kShift);
  }
}

void UnitCanvas::DashedLine(double x0, double y0, double x1, double y1, const cv::Scalar& color,
                            double thickness_px, double dash_px, double gap_px) {
  const cv::Point2d a = ToPixel(x0, y0);
  const cv::Point2d b = ToPixel(x1, y1);
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const double period = std::max(dash_px + gap_px, 1.0);
  if (length <= 0) return;
  const cv::Point2d dir((b.x - a.x) / length, (b.y - a.y) / length);
  for (double t = 0; t < length; t += period) {
    const double end = std::min(t + dash_px, length);
    cv::line(image_, Fixed(a + dir * t), Fixed(a + dir * end), color, Thickness(thickness_px),
             cv::LINE_AA, kShift);
  }
}

void UnitCanvas::CenteredText(absl::string_view text, double x, double y, double height_px,
                              const cv::Scalar& color) {
  const std::string s(text);
  const int face = cv::FONT_HERSHEY_SIMPLEX;
  // FONT_HERSHEY_SIMPLEX capitals are about 22 px tall at scale 1.
  const double font_scale = std::max(height_px / 22.0, 0.2);
  const int thickness = std::max(1, static_cast<int>(std::lround(height_px / 10)));
  int baseline = 0;
  const cv::Size size = cv::getTextSize(s, face, font_scale, thickness, &baseline);
  const cv::Point2d p = ToPixel(x, y);
  cv::putText(image_, s,
              cv::Point(static_cast<int>(std::lround(p.x - size.width / 2.0)),
                        static_cast<int>(std::lround(p.y))),
              face, font_scale, color, thickness, cv::LINE_AA);
}

}  // namespace symbolizer::sim::render
