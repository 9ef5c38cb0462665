// PDDLGym-style 2D renderers for Blocksworld and Towers of Hanoi, as pure functions from a
// per-task style (computed once from the problem: which objects are blocks, pegs, discs, their
// colours and sizes) and the atoms of one state to a BGR image. They follow PDDLGym's layout
// rules (data README §4): blocks in slots of their bottom block, a table strip, a robot bar with
// the held block under it; Hanoi pegs evenly spaced with discs whose width grows with size.
#ifndef SYMBOLIZER_SIM_SPRITE_SPRITE_RENDERERS_H_
#define SYMBOLIZER_SIM_SPRITE_SPRITE_RENDERERS_H_

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/task/atom.h"
#include "core/task/vocabulary.h"

namespace symbolizer::sim::sprite {

// PDDLGym's default image sizes (150 dpi): 480×480 for blocks, 630×225 for Hanoi.
inline constexpr int kBlocksWidth = 480;
inline constexpr int kBlocksHeight = 480;
inline constexpr int kHanoiWidth = 630;
inline constexpr int kHanoiHeight = 225;

// The output size for a request: 0 × 0 gives the default; one side 0 keeps the aspect.
cv::Size ResolveSize(int width, int height, cv::Size default_size);

struct BlocksStyle {
  std::vector<std::string> blocks;  // slot order: sorted by name
  std::vector<cv::Scalar> colors;   // per block (BGR)
};

// Blocks are the objects typed `block` (or a subtype) when the vocabulary has that type, else
// the objects that occur in on / ontable / clear / holding atoms of `init`. A block is drawn in
// the colour its name names; the others get PDDLGym's palette in name order.
BlocksStyle MakeBlocksStyle(const Vocabulary& vocabulary, const std::vector<Object>& objects,
                            const std::vector<Atom>& init);

// Draws a state given by its true atoms (on, ontable, holding; others are ignored).
cv::Mat RenderBlocks(const BlocksStyle& style, const std::vector<Atom>& atoms, cv::Size size);

struct HanoiStyle {
  std::vector<std::string> pegs;   // left to right: sorted by name
  std::vector<std::string> discs;  // largest first
  std::vector<cv::Scalar> colors;  // per disc (BGR)
};

// Discs are the objects that occur as the second argument of `smaller` (in (smaller ?x ?y), y is
// smaller than x); the other objects are pegs. A disc's size is the number of discs it is
// larger than. With `by_color`, discs take the colour in their name (else tab10 by size rank,
// smallest first); otherwise every disc is PDDLGym's red.
HanoiStyle MakeHanoiStyle(const std::vector<Object>& objects, const std::vector<Atom>& init,
                          bool by_color);

// Draws a state given by its true atoms (on; others are ignored).
cv::Mat RenderHanoi(const HanoiStyle& style, const std::vector<Atom>& atoms, cv::Size size);

}  // namespace symbolizer::sim::sprite

#endif  // SYMBOLIZER_SIM_SPRITE_SPRITE_RENDERERS_H_
