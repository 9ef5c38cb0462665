// The ViPlan Blocksworld view: coloured cubes stacked in columns, drawn in a simple oblique
// pseudo-3D on a table, with ViPlan's block colours (R G B Y O P), column labels under the
// columns and dashed separators between them, as ViPlan overlays on its Blender renders. A
// pure function of a per-task style and the atoms of one state.
#ifndef SYMBOLIZER_SIM_VIPLAN_VIPLAN_RENDER_H_
#define SYMBOLIZER_SIM_VIPLAN_VIPLAN_RENDER_H_

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/string_view.h"
#include "core/task/atom.h"
#include "core/task/vocabulary.h"

namespace symbolizer::sim::viplan {

// Twice ViPlan's 300×200 render size.
inline constexpr int kBlocksWidth = 600;
inline constexpr int kBlocksHeight = 400;

struct ColumnsStyle {
  std::vector<std::string> columns;  // left to right
  std::vector<std::string> blocks;   // sorted by name
  std::vector<cv::Scalar> colors;    // per block (BGR)
  double cube = 0.8;                 // cube edge in scene units (the scene is 6 × 4)
};

// ViPlan's RGBA for the block letters r, g, b, y, o, p (case-insensitive), else nullopt.
std::optional<cv::Scalar> ViplanBlockColor(absl::string_view name);

// Columns are the objects typed `column`, ordered left to right by the (leftOf ?a ?b) /
// (rightOf ?b ?a) facts of `init` (name order when those are missing or cyclic); blocks are
// the objects typed `block`. Colours: ViPlan's letter colours, else a colour in the name,
// else PDDLGym's palette in name order.
ColumnsStyle MakeColumnsStyle(const Vocabulary& vocabulary, const std::vector<Object>& objects,
                              const std::vector<Atom>& init);

// Draws a state given by its true atoms (incolumn, on; others are ignored).
cv::Mat RenderColumns(const ColumnsStyle& style, const std::vector<Atom>& atoms, cv::Size size);

}  // namespace symbolizer::sim::viplan

#endif  // SYMBOLIZER_SIM_VIPLAN_VIPLAN_RENDER_H_
