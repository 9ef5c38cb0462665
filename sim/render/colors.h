// Colours for rendered objects: matplotlib's named colours (objects named "red", "blue_disk2"
// are drawn in that colour), PDDLGym's block palette for other names, and a 10-colour
// categorical palette. Everything is a pure function: no process-wide colour cache, so the
// same task always looks the same whatever was rendered before.
#ifndef SYMBOLIZER_SIM_RENDER_COLORS_H_
#define SYMBOLIZER_SIM_RENDER_COLORS_H_

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "absl/strings/string_view.h"

namespace symbolizer::sim::render {

// The BGR colour of a matplotlib/CSS colour name ("red", "grey", "lightblue", ...),
// case-insensitive; nullopt for other words.
std::optional<cv::Scalar> NamedColor(absl::string_view name);

// The colour an object name asks for: the whole name when it is a colour name, else the first
// alphabetic token that is one ("green_disk1" -> green, "big-red-block" -> red).
std::optional<cv::Scalar> ColorInName(absl::string_view object_name);

// PDDLGym's block colours in the order its renderer hands them out (data README §4): the
// first 12 are PDDLGym's own sequence, further ones are spread deterministically in hue.
std::vector<cv::Scalar> PddlgymBlockPalette(size_t n);

// matplotlib's "tab10" categorical colours, cycled.
cv::Scalar Tab10(size_t index);

}  // namespace symbolizer::sim::render

#endif  // SYMBOLIZER_SIM_RENDER_COLORS_H_
