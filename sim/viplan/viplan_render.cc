#include "sim/viplan/viplan_render.h"

#include <algorithm>
#include <map>
#include <set>

#include "absl/strings/ascii.h"
#include "sim/render/canvas.h"
#include "sim/render/colors.h"

namespace symbolizer::sim::viplan {
namespace {

using render::Rgb;

constexpr double kW = 6.0, kH = 4.0;
constexpr double kTableTop = 0.9;  // blocks stand on this line
const cv::Scalar kEdge = Rgb(40, 40, 40);

cv::Scalar Mix(const cv::Scalar& c, const cv::Scalar& with, double t) {
  return c * (1 - t) + with * t;
}

// Columns in left-to-right order from the leftOf / rightOf facts: repeatedly take the column
// with no unplaced column to its left (ties by name). Falls back to name order on a cycle.
std::vector<std::string> OrderColumns(std::vector<std::string> columns,
                                      const std::vector<Atom>& init) {
  std::sort(columns.begin(), columns.end());
  std::set<std::pair<std::string, std::string>> left_of;  // (a, b): a is left of b
  const std::set<std::string> known(columns.begin(), columns.end());
  for (const Atom& a : init) {
    if (a.negated || a.args.size() != 2 || !known.count(a.args[0]) || !known.count(a.args[1])) {
      continue;
    }
    if (a.predicate == "leftof") left_of.insert({a.args[0], a.args[1]});
    if (a.predicate == "rightof") left_of.insert({a.args[1], a.args[0]});
  }
  std::vector<std::string> order;
  std::set<std::string> placed;
  while (order.size() < columns.size()) {
    bool progressed = false;
    for (const std::string& c : columns) {
      if (placed.count(c)) continue;
      bool has_left = false;
      for (const std::string& d : columns) {
        if (!placed.count(d) && d != c && left_of.count({d, c})) has_left = true;
      }
      if (!has_left) {
        order.push_back(c);
        placed.insert(c);
        progressed = true;
        break;
      }
    }
    if (!progressed) return columns;
  }
  return order;
}

}  // namespace

std::optional<cv::Scalar> ViplanBlockColor(absl::string_view name) {
  if (name.size() != 1) return std::nullopt;
  switch (absl::ascii_tolower(name[0])) {
    case 'r':
      return Rgb(255, 0, 0);
    case 'g':
      return Rgb(0, 204, 0);
    case 'b':
      return Rgb(0, 0, 204);
    case 'y':
      return Rgb(255, 255, 0);
    case 'o':
      return Rgb(255, 128, 0);
    case 'p':
      return Rgb(51, 0, 128);
    default:
      return std::nullopt;
  }
}

ColumnsStyle MakeColumnsStyle(const Vocabulary& vocabulary, const std::vector<Object>& objects,
                              const std::vector<Atom>& init) {
  ColumnsStyle style;
  std::vector<std::string> columns;
  for (const Object& o : objects) {
    if (vocabulary.IsSubtype(o.type, "column")) columns.push_back(o.name);
    if (vocabulary.IsSubtype(o.type, "block")) style.blocks.push_back(o.name);
  }
  style.columns = OrderColumns(std::move(columns), init);
  std::sort(style.blocks.begin(), style.blocks.end());
  size_t uncoloured = 0;
  for (const std::string& b : style.blocks) {
    uncoloured += (ViplanBlockColor(b) || render::ColorInName(b)) ? 0 : 1;
  }
  const std::vector<cv::Scalar> palette = render::PddlgymBlockPalette(uncoloured);
  size_t next = 0;
  for (const std::string& b : style.blocks) {
    if (auto c = ViplanBlockColor(b)) {
      style.colors.push_back(*c);
    } else if (auto named = render::ColorInName(b)) {
      style.colors.push_back(*named);
    } else {
      style.colors.push_back(palette[next++]);
    }
  }
  // Room for every block in one column below the top margin.
  style.cube =
      std::min(0.8, (kH - kTableTop - 0.35) / std::max<double>(1, style.blocks.size()) / 1.05);
  return style;
}

cv::Mat RenderColumns(const ColumnsStyle& style, const std::vector<Atom>& atoms, cv::Size size) {
  render::UnitCanvas canvas(size.width, size.height, 0, kW, 0, kH, Rgb(236, 240, 244));
  const double px = canvas.scale() / 100.0;  // 1 at 600 px wide
  const double ncol = static_cast<double>(std::max<size_t>(style.columns.size(), 1));
  const double spacing = kW / ncol;
  const double s = std::min(style.cube, 0.8 * spacing);
  const double d = 0.3 * s;  // oblique depth offset

  // Table top (a slanted slab) and its front edge.
  const cv::Point2d slab[4] = {{0.1, kTableTop - 0.45},
                               {kW - 0.1, kTableTop - 0.45},
                               {kW - 0.4, kTableTop + 0.35},
                               {0.4, kTableTop + 0.35}};
  canvas.FillPolygon(slab, 4, Rgb(196, 164, 120), Rgb(120, 90, 60), 1.5 * px);
  canvas.FillRect(0.1, kTableTop - 0.6, kW - 0.2, 0.15, Rgb(150, 115, 80), Rgb(120, 90, 60),
                  1.5 * px);

  std::map<std::string, size_t> column_of_block;
  std::map<std::string, size_t> column_index;
  for (size_t k = 0; k < style.columns.size(); ++k) column_index[style.columns[k]] = k;
  std::map<std::string, std::string> support;  // block -> block below
  for (const Atom& a : atoms) {
    if (a.negated || a.args.size() != 2) continue;
    if (a.predicate == "incolumn") {
      auto it = column_index.find(a.args[1]);
      if (it != column_index.end()) column_of_block[a.args[0]] = it->second;
    } else if (a.predicate == "on") {
      support[a.args[0]] = a.args[1];
    }
  }
  // Height of a block in its column = length of its support chain (guarded against cycles).
  auto level_of = [&](const std::string& b) {
    int level = 0;
    std::string current = b;
    std::set<std::string> seen{b};
    for (auto it = support.find(current); it != support.end(); it = support.find(current)) {
      if (!seen.insert(it->second).second) break;
      current = it->second;
      ++level;
    }
    return level;
  };
  std::vector<std::pair<int, size_t>> order;  // (level, block index): draw bottom up
  for (size_t i = 0; i < style.blocks.size(); ++i) {
    if (column_of_block.count(style.blocks[i])) order.push_back({level_of(style.blocks[i]), i});
  }
  std::sort(order.begin(), order.end());

  for (size_t k = 1; k < style.columns.size(); ++k) {
    const double x = spacing * static_cast<double>(k);
    canvas.DashedLine(x, kTableTop - 0.45, x, kH - 0.1, Rgb(90, 90, 90), 1.5 * px, 8 * px, 6 * px);
  }
  for (const auto& [level, i] : order) {
    const size_t k = column_of_block[style.blocks[i]];
    const double x0 = spacing * (static_cast<double>(k) + 0.5) - s / 2 - d / 2;
    const double y0 = kTableTop - 0.1 + level * s;
    const cv::Scalar& c = style.colors[i];
    const cv::Point2d top[4] = {
        {x0, y0 + s}, {x0 + d, y0 + s + d}, {x0 + s + d, y0 + s + d}, {x0 + s, y0 + s}};
    const cv::Point2d side[4] = {
        {x0 + s, y0}, {x0 + s + d, y0 + d}, {x0 + s + d, y0 + s + d}, {x0 + s, y0 + s}};
    canvas.FillPolygon(top, 4, Mix(c, cv::Scalar(255, 255, 255), 0.35), kEdge, 1.2 * px);
    canvas.FillPolygon(side, 4, Mix(c, cv::Scalar(0, 0, 0), 0.35), kEdge, 1.2 * px);
    canvas.FillRect(x0, y0, s, s, c, kEdge, 1.2 * px);
  }
  for (size_t k = 0; k < style.columns.size(); ++k) {
    canvas.CenteredText(absl::AsciiStrToUpper(style.columns[k]),
                        spacing * (static_cast<double>(k) + 0.5), 0.08, 16 * px, Rgb(20, 20, 20));
  }
  return canvas.image();
}

}  // namespace symbolizer::sim::viplan
