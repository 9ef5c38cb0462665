#include "sim/sprite/sprite_renderers.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "sim/render/canvas.h"
#include "sim/render/colors.h"

namespace symbolizer::sim::sprite {
namespace {

using render::Rgb;
using render::UnitCanvas;

const cv::Scalar kEdge = Rgb(51, 51, 51);
const cv::Scalar kTable = Rgb(128, 51, 0);
const cv::Scalar kRobot = Rgb(102, 102, 102);
const cv::Scalar kPeg = Rgb(128, 128, 128);
const cv::Scalar kDiscRed = Rgb(204, 26, 26);

// matplotlib's 1 pt edge at 150 dpi is about 2 px on PDDLGym's 480 px blocks image, whose scale
// is 480 / 3.3 px per unit; keep the same edge-to-scene ratio at every size.
double EdgePx(const UnitCanvas& canvas) {
  return std::max(1.0, 150.0 / 72.0 * canvas.scale() / (480.0 / 3.3));
}

bool IsBlockPredicate(const std::string& p) {
  return p == "on" || p == "ontable" || p == "clear" || p == "holding";
}

}  // namespace

cv::Size ResolveSize(int width, int height, cv::Size default_size) {
  if (width <= 0 && height <= 0) return default_size;
  if (width <= 0) {
    width = std::max(1, static_cast<int>(std::lround(static_cast<double>(height) *
                                                     default_size.width / default_size.height)));
  } else if (height <= 0) {
    height = std::max(1, static_cast<int>(std::lround(static_cast<double>(width) *
                                                      default_size.height / default_size.width)));
  }
  return cv::Size(width, height);
}

BlocksStyle MakeBlocksStyle(const Vocabulary& vocabulary, const std::vector<Object>& objects,
                            const std::vector<Atom>& init) {
  std::set<std::string> names;
  if (vocabulary.HasType("block")) {
    for (const Object& o : objects) {
      if (vocabulary.IsSubtype(o.type, "block")) names.insert(o.name);
    }
  } else {
    for (const Atom& a : init) {
      if (!IsBlockPredicate(a.predicate)) continue;
      for (const std::string& arg : a.args) names.insert(arg);
    }
  }
  BlocksStyle style;
  style.blocks.assign(names.begin(), names.end());
  size_t uncoloured = 0;
  for (const std::string& b : style.blocks) uncoloured += render::ColorInName(b) ? 0 : 1;
  const std::vector<cv::Scalar> palette = render::PddlgymBlockPalette(uncoloured);
  size_t next = 0;
  for (const std::string& b : style.blocks) {
    if (auto c = render::ColorInName(b)) {
      style.colors.push_back(*c);
    } else {
      style.colors.push_back(palette[next++]);
    }
  }
  return style;
}

cv::Mat RenderBlocks(const BlocksStyle& style, const std::vector<Atom>& atoms, cv::Size size) {
  constexpr double kW = 3.2, kH = 3.2;
  UnitCanvas canvas(size.width, size.height, -0.05, kW + 0.05, -0.05, kH + 0.05);
  const double edge = EdgePx(canvas);
  const size_t n = std::max<size_t>(style.blocks.size(), 1);
  // PDDLGym's sizes, with a floor so that 8+ blocks do not shrink to nothing (identical up to 7).
  const double slot = kW / static_cast<double>(n);
  const double block_w = std::max(slot - 0.16, 0.5 * slot);
  const double block_h =
      std::max(2.4 / static_cast<double>(n) - 0.16, 1.2 / static_cast<double>(n));
  const double table_h = 0.15 * kH;

  std::map<std::string, size_t> index;
  for (size_t i = 0; i < style.blocks.size(); ++i) index[style.blocks[i]] = i;
  std::map<std::string, std::string> above;  // y -> x for (on x y)
  std::set<std::string> supported, held;
  for (const Atom& a : atoms) {
    if (a.negated) continue;
    if (a.predicate == "on" && a.args.size() == 2) {
      above[a.args[1]] = a.args[0];
      supported.insert(a.args[0]);
    } else if (a.predicate == "holding" && a.args.size() == 1) {
      held.insert(a.args[0]);
    }
  }

  canvas.FillRect(0, 0, kW, table_h, kTable, kEdge, edge);
  for (size_t i = 0; i < style.blocks.size(); ++i) {
    const std::string& bottom = style.blocks[i];
    if (supported.count(bottom) || held.count(bottom)) continue;  // not the bottom of a pile
    const double x = 0.08 + static_cast<double>(i) * slot;
    std::string current = bottom;
    std::set<std::string> drawn;
    for (int j = 0; drawn.insert(current).second; ++j) {  // stops on a (malformed) cycle
      auto it = index.find(current);
      if (it != index.end()) {
        canvas.FillRect(x, table_h + j * block_h, block_w, block_h, style.colors[it->second], kEdge,
                        edge);
      }
      auto up = above.find(current);
      if (up == above.end()) break;
      current = up->second;
    }
  }
  const double robot_w = 1.4 * block_w;
  const double robot_h = 0.1 * kH;
  canvas.FillRect(kW / 2 - robot_w / 2, kH - robot_h, robot_w, robot_h, kRobot, kEdge, edge);
  for (const std::string& h : held) {
    auto it = index.find(h);
    if (it == index.end()) continue;
    canvas.FillRect(kW / 2 - block_w / 2, kH - robot_h - block_h / 3, block_w, block_h,
                    style.colors[it->second], kEdge, edge);
  }
  return canvas.image();
}

HanoiStyle MakeHanoiStyle(const std::vector<Object>& objects, const std::vector<Atom>& init,
                          bool by_color) {
  std::map<std::string, int> larger_than;  // disc -> number of discs it is larger than
  std::set<std::string> discs;
  for (const Atom& a : init) {
    if (a.predicate == "smaller" && a.args.size() == 2) discs.insert(a.args[1]);
  }
  for (const std::string& d : discs) larger_than[d] = 0;
  for (const Atom& a : init) {
    if (a.predicate == "smaller" && a.args.size() == 2 && discs.count(a.args[0])) {
      ++larger_than[a.args[0]];
    }
  }
  HanoiStyle style;
  std::set<std::string> pegs;
  for (const Object& o : objects) {
    if (!discs.count(o.name)) pegs.insert(o.name);
  }
  style.pegs.assign(pegs.begin(), pegs.end());
  style.discs.assign(discs.begin(), discs.end());
  std::stable_sort(
      style.discs.begin(), style.discs.end(),
      [&](const std::string& a, const std::string& b) { return larger_than[a] > larger_than[b]; });
  const size_t n = style.discs.size();
  for (size_t i = 0; i < n; ++i) {
    if (!by_color) {
      style.colors.push_back(kDiscRed);
    } else if (auto c = render::ColorInName(style.discs[i])) {
      style.colors.push_back(*c);
    } else {
      style.colors.push_back(render::Tab10(n - 1 - i));  // size rank, smallest first
    }
  }
  return style;
}

cv::Mat RenderHanoi(const HanoiStyle& style, const std::vector<Atom>& atoms, cv::Size size) {
  constexpr double kW = 4.2, kH = 1.5;
  UnitCanvas canvas(size.width, size.height, -0.05, kW + 0.05, -0.05, kH + 0.05);
  const double edge = EdgePx(canvas);
  const double p = static_cast<double>(std::max<size_t>(style.pegs.size(), 1));
  const double n = static_cast<double>(std::max<size_t>(style.discs.size(), 1));
  const double peg_w = 0.42 / p;
  const double disc_h = 0.9 / n;
  const double max_w = kW / p - 0.42;
  const double min_w = max_w / 3;

  std::map<std::string, std::string> above;
  for (const Atom& a : atoms) {
    if (!a.negated && a.predicate == "on" && a.args.size() == 2) above[a.args[1]] = a.args[0];
  }
  std::map<std::string, size_t> disc_index;
  for (size_t i = 0; i < style.discs.size(); ++i) disc_index[style.discs[i]] = i;

  for (size_t k = 0; k < style.pegs.size(); ++k) {
    const double cx = (static_cast<double>(k) + 0.5) * kW / p;
    canvas.FillRect(cx - peg_w / 2, 0, peg_w, kH - 0.3, kPeg, kEdge, edge);
  }
  for (size_t k = 0; k < style.pegs.size(); ++k) {
    const double cx = (static_cast<double>(k) + 0.5) * kW / p;
    std::string current = style.pegs[k];
    std::set<std::string> seen{current};
    for (int level = 0;; ++level) {
      auto up = above.find(current);
      if (up == above.end() || !seen.insert(up->second).second) break;
      current = up->second;
      auto it = disc_index.find(current);
      if (it == disc_index.end()) break;
      const double rank = static_cast<double>(it->second);  // 0 = largest
      const double w = style.discs.size() > 1 ? max_w - rank * (max_w - min_w) / (n - 1) : max_w;
      canvas.FillRect(cx - w / 2, level * disc_h, w, disc_h, style.colors[it->second], kEdge, edge);
    }
  }
  return canvas.image();
}

}  // namespace symbolizer::sim::sprite
