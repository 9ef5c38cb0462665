// Frames of a plan laid out as one picture: left to right, optionally wrapped into rows, with a
// gap of background colour between and around them.
#ifndef SYMBOLIZER_SIM_RENDER_STRIP_H_
#define SYMBOLIZER_SIM_RENDER_STRIP_H_

#include <opencv2/core.hpp>

#include "absl/types/span.h"

namespace symbolizer::sim::render {

struct StripOptions {
  // Frames per row; 0 puts every frame in one row.
  int columns = 0;
  // Pixels between neighbouring frames and around the whole picture.
  int gap = 8;
  // BGR colour of the gaps and of the unused cells of the last row.
  cv::Scalar background = cv::Scalar(255, 255, 255);
};

// The frames in reading order on a grid. Every frame is first scaled to the tallest frame's
// height (aspect kept); a column is as wide as its widest scaled frame and a narrower frame is
// centred in it. Grey and BGRA frames become BGR, empty frames are skipped;
// no frames give an empty Mat. Frames of one size w x h in c columns and r rows give a
// (c * w + (c + 1) * gap) x (r * h + (r + 1) * gap) picture.
cv::Mat FrameStrip(absl::Span<const cv::Mat> frames, const StripOptions& options = {});

}  // namespace symbolizer::sim::render

#endif  // SYMBOLIZER_SIM_RENDER_STRIP_H_
