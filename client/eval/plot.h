// Minimal PNG charts drawn with OpenCV for the evaluation reports (success rate vs grounding
// noise, search time vs problem size): axes with ticks, a legend, lines or scatter points, a
// linear or log-10 y axis. No plotting library is among the project's Debian packages.
#ifndef SYMBOLIZER_CLIENT_EVAL_PLOT_H_
#define SYMBOLIZER_CLIENT_EVAL_PLOT_H_

#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"

namespace symbolizer::eval {

struct Series {
  std::string name;
  std::vector<std::pair<double, double>> points;  // (x, y), drawn in x order when lines
};

struct Chart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
  bool lines = true;   // false: scatter
  bool log_y = false;  // y > 0 only; other points are left out
  int width = 900;
  int height = 560;
};

// The chart as PNG bytes. INVALID_ARGUMENT for a chart without any point.
absl::StatusOr<std::string> DrawChartPng(const Chart& chart);

}  // namespace symbolizer::eval

#endif  // SYMBOLIZER_CLIENT_EVAL_PLOT_H_
