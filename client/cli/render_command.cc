#include "client/cli/render_command.h"

#include <filesystem>
#include <iostream>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "core/image/image_codec.h"
#include "core/util/file_io.h"
#include "core/util/status_macros.h"
#include "sim/render/strip.h"

#ifndef SYMBOLIZER_RENDER_COMMAND_LOGIC_ONLY
#include "absl/flags/flag.h"
#include "client/cli/flags.h"

ABSL_FLAG(std::string, plan, "",
          "render: a plan file (one action per line, \"(unstack a b)\"); renders every step");
ABSL_FLAG(int, width, 0, "render: image width in pixels (0: the world's default)");
ABSL_FLAG(int, height, 0, "render: image height in pixels (0: keep the aspect)");
#endif

namespace symbolizer::cli {
namespace {

namespace render = ::symbolizer::sim::render;

// "dir/name.png" -> "dir/name_step003.png".
std::string StepPath(const std::string& out_path, size_t step) {
  const std::filesystem::path p(out_path);
  std::filesystem::path result =
      p.parent_path() /
      absl::StrFormat("%s_step%03d%s", p.stem().string(), step, p.extension().string());
  return result.string();
}

// Plan lines: blank lines and ';' comments are skipped; "(pick-up a)", "pick-up(a)", "pick-up a".
absl::StatusOr<std::vector<GroundAction>> ParsePlan(absl::string_view text,
                                                    const std::string& path) {
  std::vector<GroundAction> plan;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    line = absl::StripAsciiWhitespace(line);
    if (line.empty() || line[0] == ';') continue;
    auto action = ParseGroundAction(line);
    if (!action.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ":", line_number, ": ", action.status().message()));
    }
    plan.push_back(*std::move(action));
  }
  return plan;
}

}  // namespace

absl::StatusOr<std::vector<std::string>> RunRender(const sim::WorldRegistry& registry,
                                                   const RenderRequest& request) {
  if (request.world.empty()) return absl::InvalidArgumentError("--world is required");
  if (request.problem_path.empty()) return absl::InvalidArgumentError("--problem is required");
  if (request.out_path.empty()) return absl::InvalidArgumentError("--out is required");
  SYM_ASSIGN_OR_RETURN(const sim::World* world, registry.Find(request.world));
  TaskSpec spec;
  spec.world = request.world;
  if (!request.domain_path.empty()) {
    SYM_ASSIGN_OR_RETURN(spec.domain_pddl, ReadTextFile(request.domain_path, "domain"));
  }
  SYM_ASSIGN_OR_RETURN(spec.problem_pddl, ReadTextFile(request.problem_path, "problem"));
  spec.options_json = request.options_json;
  if (!request.format.empty() && request.format != "text" && request.format != "pddl") {
    return absl::InvalidArgumentError(absl::StrCat("render --format ", request.format,
                                                   ": expected text (the observation) or pddl"));
  }
  if (request.format == "pddl" && !request.plan_path.empty()) {
    return absl::InvalidArgumentError("render --format pddl writes the initial state; drop --plan");
  }
  SYM_ASSIGN_OR_RETURN(std::shared_ptr<const sim::WorldTask> task, world->Compile(spec));
  if (request.format == "pddl") {
    const std::string completed = task->CompletedProblemPddl();
    SYM_RETURN_IF_ERROR(
        WriteFile(request.out_path, completed.empty() ? spec.problem_pddl : completed));
    return std::vector<std::string>{request.out_path};
  }

  std::vector<State> states{task->info().initial};
  if (!request.plan_path.empty()) {
    SYM_ASSIGN_OR_RETURN(const std::string plan_text, ReadFile(request.plan_path, "plan"));
    SYM_ASSIGN_OR_RETURN(const std::vector<GroundAction> plan,
                         ParsePlan(plan_text, request.plan_path));
    for (size_t i = 0; i < plan.size(); ++i) {
      const std::optional<ActionId> id = task->info().FindAction(plan[i]);
      if (!id) {
        return absl::InvalidArgumentError(absl::StrCat(
            "plan step ", i + 1, ": ", plan[i].ToString(), " is not an action of this task"));
      }
      SYM_ASSIGN_OR_RETURN(std::optional<State> next, task->Step(states.back().view(), *id));
      if (!next) {
        return absl::InvalidArgumentError(
            absl::StrCat("plan step ", i + 1, ": ", plan[i].ToString(), " is not applicable"));
      }
      states.push_back(*std::move(next));
    }
  }

  sim::RenderOptions options;
  options.width = request.width;
  options.height = request.height;
  std::vector<Observation> observations;
  for (const State& s : states) {
    SYM_ASSIGN_OR_RETURN(Observation obs, task->Render(s.view(), options));
    observations.push_back(std::move(obs));
  }
  const bool image = observations.front().has_image();
  image::ImageFormat format = image::ImageFormat::kPng;
  if (image) {
    SYM_ASSIGN_OR_RETURN(format, image::FormatForPath(request.out_path));
  } else if (image::FormatForPath(request.out_path).ok()) {
    // Text in a file named .png would be a file no image viewer opens.
    return absl::InvalidArgumentError(absl::StrCat(
        "world '", request.world, "' renders text, not images: write it to a .txt file, not ",
        request.out_path));
  }
  // Observation bytes are PNG; re-encode only when the file asks for JPEG.
  auto bytes_for = [&](const Observation& obs) -> absl::StatusOr<std::string> {
    if (format == image::ImageFormat::kPng && obs.mime_type == "image/png") return obs.image;
    SYM_ASSIGN_OR_RETURN(cv::Mat m, image::DecodeImage(obs.image));
    return image::EncodeImage(m, format);
  };

  std::vector<std::string> written;
  if (states.size() == 1) {
    if (image) {
      SYM_ASSIGN_OR_RETURN(const std::string bytes, bytes_for(observations[0]));
      SYM_RETURN_IF_ERROR(WriteFile(request.out_path, bytes));
    } else {
      SYM_RETURN_IF_ERROR(WriteFile(request.out_path, observations[0].text));
    }
    written.push_back(request.out_path);
    return written;
  }
  std::vector<cv::Mat> frames;
  std::string all_text;
  for (size_t i = 0; i < observations.size(); ++i) {
    const std::string path = StepPath(request.out_path, i);
    if (image) {
      SYM_ASSIGN_OR_RETURN(const std::string bytes, bytes_for(observations[i]));
      SYM_RETURN_IF_ERROR(WriteFile(path, bytes));
      SYM_ASSIGN_OR_RETURN(cv::Mat frame, image::DecodeImage(observations[i].image));
      frames.push_back(std::move(frame));
    } else {
      SYM_RETURN_IF_ERROR(WriteFile(path, observations[i].text));
      absl::StrAppend(&all_text,
                      i == 0 ? "Initial state:\n" : absl::StrCat("After step ", i, ":\n"),
                      observations[i].text, "\n");
    }
    written.push_back(path);
  }
  if (image) {
    // A grey gap tells the frames apart on white backgrounds.
    render::StripOptions strip_options;
    strip_options.background = cv::Scalar(200, 200, 200);
    const cv::Mat strip_image = render::FrameStrip(frames, strip_options);
    SYM_ASSIGN_OR_RETURN(const std::string strip, image::EncodeImage(strip_image, format));
    SYM_RETURN_IF_ERROR(WriteFile(request.out_path, strip));
  } else {
    SYM_RETURN_IF_ERROR(WriteFile(request.out_path, all_text));
  }
  written.push_back(request.out_path);
  return written;
}

#ifndef SYMBOLIZER_RENDER_COMMAND_LOGIC_ONLY
int RunRenderCommand(int argc, char** argv) {
  constexpr const char* kUsage =
      "usage: symbolizer render --world NAME [--domain FILE] --problem FILE --out FILE.png\n"
      "                         [--plan FILE] [--width N] [--height N] [--world_options JSON]\n"
      "                         [--format text|pddl]\n"
      "Writes the initial state's observation to --out; with --plan (one action per line,\n"
      "\"(unstack a b)\"), also FILE_stepNNN.png for the initial state and after every action,\n"
      "and --out becomes the horizontal strip of all steps. Text worlds write text.\n"
      "--format pddl writes the problem with the :init the world starts from instead\n"
      "(viplan-household: the completed scene).\n";
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      std::cout << kUsage;
      return 0;
    }
  }
  RenderRequest request;
  request.world = absl::GetFlag(FLAGS_world);
  request.domain_path = absl::GetFlag(FLAGS_domain);
  request.problem_path = absl::GetFlag(FLAGS_problem);
  request.out_path = absl::GetFlag(FLAGS_out);
  request.plan_path = absl::GetFlag(FLAGS_plan);
  request.options_json = absl::GetFlag(FLAGS_world_options);
  request.width = absl::GetFlag(FLAGS_width);
  request.height = absl::GetFlag(FLAGS_height);
  request.format = absl::GetFlag(FLAGS_format);
  if (request.world.empty() || request.problem_path.empty() || request.out_path.empty()) {
    std::cerr << kUsage;
    return 2;
  }
  sim::WorldRegistry registry;
  sim::RegisterBuiltinWorlds(registry);
  auto written = RunRender(registry, request);
  if (!written.ok()) {
    std::cerr << "symbolizer render: "
              << WithFilePaths(std::string(written.status().message()), request.domain_path,
                               request.problem_path)
              << "\n";
    return 1;
  }
  for (const std::string& path : *written) std::cout << "wrote " << path << "\n";
  return 0;
}
#endif

}  // namespace symbolizer::cli
