// Animated GIF (GIF89a) encoding of rendered frames: plan animations one frame per step, written
// by giflib (one global palette for all frames, NETSCAPE2.0 looping).
// Deterministic: the same frames and options always give the same bytes.
#ifndef SYMBOLIZER_SIM_RENDER_GIF_H_
#define SYMBOLIZER_SIM_RENDER_GIF_H_

#include <opencv2/core.hpp>
#include <string>

#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace symbolizer::sim::render {

struct GifOptions {
  // Display time of every frame. GIF counts centiseconds, so this is rounded to 10 ms.
  int delay_ms = 500;
  // Written in the NETSCAPE2.0 extension: 0 loops forever, n plays the animation n + 1 times.
  int loop_count = 0;
};

// Encodes 8-bit BGR or grey frames, all of one size, as an animated GIF.
//
// Palette: when all frames together use at most 256 colours (flat sprite scenes usually do)
// those colours are the palette and the GIF is lossless; otherwise median cut over all frames
// picks 256 colours and each pixel takes the nearest (no dithering: it would speckle the flat
// areas that rendered scenes are made of). giflib writes the file (LZW, blocks, extensions). After
// the first frame only the rectangle that changed is stored, so a plan where one block moves per
// step stays small.
//
// INVALID_ARGUMENT for no frames, an empty, non-8-bit or differently sized frame, or a size
// GIF cannot store (over 65535 pixels a side).
absl::StatusOr<std::string> EncodeGif(absl::Span<const cv::Mat> frames,
                                      const GifOptions& options = {});

}  // namespace symbolizer::sim::render

#endif  // SYMBOLIZER_SIM_RENDER_GIF_H_
