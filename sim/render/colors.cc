#include "sim/render/colors.h"

#include <array>
#include <cmath>
#include <string>

#include "absl/strings/ascii.h"
#include "sim/render/canvas.h"

namespace symbolizer::sim::render {
namespace {

struct NamedRgb {
  const char* name;
  int r, g, b;
};

// matplotlib's CSS4 values for the colour words people use in object names.
constexpr std::array<NamedRgb, 49> kNamed = {{
    {"red", 255, 0, 0},           {"green", 0, 128, 0},         {"blue", 0, 0, 255},
    {"yellow", 255, 255, 0},      {"orange", 255, 165, 0},      {"purple", 128, 0, 128},
    {"grey", 128, 128, 128},      {"gray", 128, 128, 128},      {"black", 0, 0, 0},
    {"white", 255, 255, 255},     {"pink", 255, 192, 203},      {"brown", 165, 42, 42},
    {"cyan", 0, 255, 255},        {"magenta", 255, 0, 255},     {"violet", 238, 130, 238},
    {"lime", 0, 255, 0},          {"navy", 0, 0, 128},          {"teal", 0, 128, 128},
    {"olive", 128, 128, 0},       {"maroon", 128, 0, 0},        {"gold", 255, 215, 0},
    {"silver", 192, 192, 192},    {"beige", 245, 245, 220},     {"tan", 210, 180, 140},
    {"turquoise", 64, 224, 208},  {"indigo", 75, 0, 130},       {"lightblue", 173, 216, 230},
    {"darkblue", 0, 0, 139},      {"skyblue", 135, 206, 235},   {"lightgreen", 144, 238, 144},
    {"darkgreen", 0, 100, 0},     {"darkred", 139, 0, 0},       {"salmon", 250, 128, 114},
    {"khaki", 240, 230, 140},     {"coral", 255, 127, 80},      {"crimson", 220, 20, 60},
    {"lavender", 230, 230, 250},  {"darkgrey", 169, 169, 169},  {"darkgray", 169, 169, 169},
    {"lightgrey", 211, 211, 211}, {"lightgray", 211, 211, 211}, {"aqua", 0, 255, 255},
    {"fuchsia", 255, 0, 255},     {"chocolate", 210, 105, 30},  {"orchid", 218, 112, 214},
    {"plum", 221, 160, 221},      {"ivory", 255, 255, 240},     {"wheat", 245, 222, 179},
    {"peru", 205, 133, 63},
}};

// PDDLGym blocks.py's colour sequence from numpy RandomState(0) (data README §4).
constexpr std::array<std::array<int, 3>, 12> kPddlgym = {{
    {230, 26, 26},
    {112, 227, 246},
    {41, 28, 167},
    {38, 221, 41},
    {242, 186, 65},
    {245, 59, 242},
    {70, 95, 50},
    {117, 225, 117},
    {251, 247, 231},
    {229, 104, 141},
    {120, 96, 250},
    {16, 155, 122},
}};

constexpr std::array<std::array<int, 3>, 10> kTab10 = {{
    {31, 119, 180},
    {255, 127, 14},
    {44, 160, 44},
    {214, 39, 40},
    {148, 103, 189},
    {140, 86, 75},
    {227, 119, 194},
    {127, 127, 127},
    {188, 189, 34},
    {23, 190, 207},
}};

// HSV (h in [0, 360), s and v in [0, 1]) to a BGR scalar.
cv::Scalar Hsv(double h, double s, double v) {
  const double c = v * s;
  const double hp = std::fmod(h, 360.0) / 60.0;
  const double x = c * (1 - std::fabs(std::fmod(hp, 2.0) - 1));
  double r = 0, g = 0, b = 0;
  if (hp < 1) {
    r = c;
    g = x;
  } else if (hp < 2) {
    r = x;
    g = c;
  } else if (hp < 3) {
    g = c;
    b = x;
  } else if (hp < 4) {
    g = x;
    b = c;
  } else if (hp < 5) {
    r = x;
    b = c;
  } else {
    r = c;
    b = x;
  }
  const double m = v - c;
  auto to8 = [m](double u) { return static_cast<int>(std::lround((u + m) * 255)); };
  return Rgb(to8(r), to8(g), to8(b));
}

}  // namespace

std::optional<cv::Scalar> NamedColor(absl::string_view name) {
  const std::string lower = absl::AsciiStrToLower(name);
  for (const NamedRgb& c : kNamed) {
    if (lower == c.name) return Rgb(c.r, c.g, c.b);
  }
  return std::nullopt;
}

std::optional<cv::Scalar> ColorInName(absl::string_view object_name) {
  if (auto whole = NamedColor(object_name)) return whole;
  size_t i = 0;
  while (i < object_name.size()) {
    while (i < object_name.size() && !absl::ascii_isalpha(object_name[i])) ++i;
    size_t j = i;
    while (j < object_name.size() && absl::ascii_isalpha(object_name[j])) ++j;
    if (j > i) {
      if (auto c = NamedColor(object_name.substr(i, j - i))) return c;
    }
    i = j;
  }
  return std::nullopt;
}

std::vector<cv::Scalar> PddlgymBlockPalette(size_t n) {
  std::vector<cv::Scalar> out;
  out.reserve(n);
  for (size_t k = 0; k < n; ++k) {
    if (k < kPddlgym.size()) {
      out.push_back(Rgb(kPddlgym[k][0], kPddlgym[k][1], kPddlgym[k][2]));
    } else {
      // Golden-angle hue steps keep neighbours apart; two value levels double the range.
      const double hue =
          std::fmod(17.0 + 137.508 * static_cast<double>(k - kPddlgym.size()), 360.0);
      out.push_back(Hsv(hue, 0.75, (k % 2 == 0) ? 0.95 : 0.65));
    }
  }
  return out;
}

cv::Scalar Tab10(size_t index) {
  const auto& c = kTab10[index % kTab10.size()];
  return Rgb(c[0], c[1], c[2]);
}

}  // namespace symbolizer::sim::render
