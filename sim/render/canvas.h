// A drawing surface in "figure units" (y up, like matplotlib axes) over an 8-bit BGR cv::Mat.
// The sprite renderers describe scenes in the units PDDLGym uses and this class maps them to
// pixels with equal aspect, centred, at any output size, so one layout serves every resolution.
// Rectangles are filled, then outlined anti-aliased with sub-pixel precision.
#ifndef SYMBOLIZER_SIM_RENDER_CANVAS_H_
#define SYMBOLIZER_SIM_RENDER_CANVAS_H_

#include <opencv2/core.hpp>

#include "absl/strings/string_view.h"

namespace symbolizer::sim::render {

// An RGB colour as the BGR cv::Scalar OpenCV draws with.
inline cv::Scalar Rgb(int r, int g, int b) { return cv::Scalar(b, g, r); }

class UnitCanvas {
 public:
  // A white `width_px` × `height_px` image showing the unit box [x_min, x_max] × [y_min, y_max]
  // with equal aspect, centred in whichever direction has room to spare.
  UnitCanvas(int width_px, int height_px, double x_min, double x_max, double y_min, double y_max,
             const cv::Scalar& background = cv::Scalar(255, 255, 255));

  cv::Mat& image() { return image_; }
  const cv::Mat& image() const { return image_; }
  // Pixels per unit.
  double scale() const { return scale_; }
  cv::Point2d ToPixel(double x, double y) const;

  // Axis-aligned rectangle with lower-left corner (x, y), filled with `fill` and outlined with
  // an anti-aliased `edge` line `edge_px` pixels wide (no outline when edge_px <= 0).
  void FillRect(double x, double y, double w, double h, const cv::Scalar& fill,
                const cv::Scalar& edge, double edge_px);
  // A convex polygon in units (pseudo-3D faces).
  void FillPolygon(const cv::Point2d* points, int n, const cv::Scalar& fill, const cv::Scalar& edge,
                   double edge_px);
  // A dashed line from (x0, y0) to (x1, y1); dash and gap lengths in pixels.
  void DashedLine(double x0, double y0, double x1, double y1, const cv::Scalar& color,
                  double thickness_px, double dash_px, double gap_px);
  // Text whose baseline is centred at unit point (x, y); height in pixels of a capital letter.
  void CenteredText(absl::string_view text, double x, double y, double height_px,
                    const cv::Scalar& color);

 private:
  cv::Mat image_;
  double scale_ = 1;
  double x_min_ = 0;
  double y_min_ = 0;
  double offset_x_ = 0;  // pixels of blank margin at the left
  double offset_y_ = 0;  // pixels of blank margin at the bottom
};

}  // namespace symbolizer::sim::render

#endif  // SYMBOLIZER_SIM_RENDER_CANVAS_H_
