// Pictures of a plan for `symbolizer plan --picture_strip FILE.png --gif FILE.gif`: the plan is
// replayed in the simulator service (Reset, then Step per action), every state along it is
// rendered with the Render RPC, and the frames (initial state first) become a strip and/or an
// animated GIF (sim/render does the composition and encoding).
#ifndef SYMBOLIZER_CLIENT_CLI_PLAN_PICTURE_H_
#define SYMBOLIZER_CLIENT_CLI_PLAN_PICTURE_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "client/simulator_client.h"
#include "core/task/task.h"
#include "core/util/deadline.h"

namespace symbolizer::cli {

struct PlanPictureOptions {
  std::string strip_path;  // FILE.png / FILE.jpg; empty: no strip
  std::string gif_path;    // FILE.gif; empty: no GIF
  int strip_columns = 0;   // frames per strip row; 0: one row
  int strip_gap = 8;       // grey pixels between frames
  int gif_delay_ms = 500;
  int frame_width = 0;  // 0: the world's default render size
  int frame_height = 0;

  bool wanted() const { return !strip_path.empty() || !gif_path.empty(); }
};

// Checks the options before any planning: known image extensions (.png/.jpg/.jpeg for the
// strip, .gif for the GIF) and non-negative numbers. INVALID_ARGUMENT naming the flag.
absl::Status CheckPlanPictureOptions(const PlanPictureOptions& options);

// Replays `plan` from `spec`'s initial state and writes the requested files; returns the number
// of frames (plan length + 1). INVALID_ARGUMENT when the world renders text rather than images,
// an action is not one of the task or does not apply, or a file cannot be written; simulator
// RPC errors as they come.
absl::StatusOr<int> WritePlanPictures(client::SimulatorClient& simulator, const TaskSpec& spec,
                                      absl::Span<const GroundAction> plan,
                                      const PlanPictureOptions& options, const Deadline& deadline);

}  // namespace symbolizer::cli

#endif  // SYMBOLIZER_CLIENT_CLI_PLAN_PICTURE_H_
