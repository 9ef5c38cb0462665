#include "client/cli/plan_picture.h"

#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/image/image_codec.h"
#include "core/util/file_io.h"
#include "core/util/status_macros.h"
#include "sim/render/gif.h"
#include "sim/render/strip.h"

namespace symbolizer::cli {
namespace {

namespace render = ::symbolizer::sim::render;

}  // namespace

absl::Status CheckPlanPictureOptions(const PlanPictureOptions& options) {
  if (!options.strip_path.empty()) {
    absl::StatusOr<image::ImageFormat> format = image::FormatForPath(options.strip_path);
    if (!format.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("--picture_strip: ", format.status().message()));
    }
  }
  if (!options.gif_path.empty() &&
      !absl::EndsWith(absl::AsciiStrToLower(options.gif_path), ".gif")) {
    return absl::InvalidArgumentError(
        absl::StrCat("--gif: '", options.gif_path, "' does not end in .gif"));
  }
  if (options.strip_columns < 0 || options.strip_gap < 0 || options.gif_delay_ms < 0 ||
      options.frame_width < 0 || options.frame_height < 0) {
    return absl::InvalidArgumentError(
        "--strip_columns, --strip_gap, --gif_delay_ms, --frame_width and --frame_height must "
        "not be negative");
  }
  return absl::OkStatus();
}

absl::StatusOr<int> WritePlanPictures(client::SimulatorClient& simulator, const TaskSpec& spec,
                                      absl::Span<const GroundAction> plan,
                                      const PlanPictureOptions& options, const Deadline& deadline) {
  SYM_ASSIGN_OR_RETURN(ResetResult reset, simulator.Reset(spec, /*render=*/false, deadline));
  const TaskInfo& info = reset.info;
  std::vector<State> states{info.initial};
  for (size_t i = 0; i < plan.size(); ++i) {
    const std::optional<ActionId> id = info.FindAction(plan[i]);
    if (!id) {
      return absl::InvalidArgumentError(absl::StrCat("plan step ", i + 1, ": ", plan[i].ToString(),
                                                     " is not an action of this task"));
    }
    SYM_ASSIGN_OR_RETURN(std::optional<State> next,
                         simulator.Step(spec, states.back(), *id, deadline));
    if (!next) {
      return absl::InvalidArgumentError(
          absl::StrCat("plan step ", i + 1, ": ", plan[i].ToString(), " is not applicable"));
    }
    states.push_back(*std::move(next));
  }

  client::RenderSettings settings;
  settings.width = options.frame_width;
  settings.height = options.frame_height;
  settings.format = "png";
  std::vector<cv::Mat> frames;
  for (const State& state : states) {
    SYM_ASSIGN_OR_RETURN(Observation observation,
                         simulator.Render(spec, state, settings, deadline));
    if (!observation.has_image()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "world '", spec.world,
          "' renders text, not images: pictures need an image world (e.g. sprite-blocks)"));
    }
    SYM_ASSIGN_OR_RETURN(cv::Mat frame, image::DecodeImage(observation.image));
    frames.push_back(std::move(frame));
  }

  if (!options.strip_path.empty()) {
    render::StripOptions strip;
    strip.columns = options.strip_columns;
    strip.gap = options.strip_gap;
    strip.background = cv::Scalar(200, 200, 200);  // grey tells white frames apart
    SYM_ASSIGN_OR_RETURN(image::ImageFormat format, image::FormatForPath(options.strip_path));
    SYM_ASSIGN_OR_RETURN(const std::string bytes,
                         image::EncodeImage(render::FrameStrip(frames, strip), format));
    SYM_RETURN_IF_ERROR(WriteFile(options.strip_path, bytes));
  }
  if (!options.gif_path.empty()) {
    render::GifOptions gif;
    gif.delay_ms = options.gif_delay_ms;
    SYM_ASSIGN_OR_RETURN(const std::string bytes, render::EncodeGif(frames, gif));
    SYM_RETURN_IF_ERROR(WriteFile(options.gif_path, bytes));
  }
  return static_cast<int>(frames.size());
}

}  // namespace symbolizer::cli
