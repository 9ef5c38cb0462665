#include "client/cli/plan_command.h"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/time/time.h"
#include "client/channel.h"
#include "client/cli/flags.h"
#include "client/cli/plan_picture.h"
#include "client/cli/progress.h"
#include "client/planner_client.h"
#include "client/simulator_client.h"
#include "core/grounding/grounder_factory.h"
#include "core/util/file_io.h"
#include "core/util/status_macros.h"
#include "nlohmann/json.hpp"
#include "proto/convert/convert.h"
#include "server/embedded/embedded_services.h"
#include "server/grounding/grounder_flags.h"

ABSL_FLAG(bool, quiet, false, "plan: no progress (and no picture notes) on stderr");
ABSL_FLAG(double, progress_interval, 1.0,
          "plan: seconds of search between progress lines when stderr is not a terminal");
ABSL_FLAG(std::string, picture_strip, "",
          "plan: write the solved plan as FILE.png, one rendered frame per step (initial first)");
ABSL_FLAG(std::string, gif, "", "plan: write the solved plan as an animated FILE.gif");
ABSL_FLAG(int, gif_delay_ms, 500, "plan: display time of each GIF frame in milliseconds");
ABSL_FLAG(int, strip_columns, 0, "plan: frames per row of the picture strip; 0: one row");
ABSL_FLAG(int, strip_gap, 8, "plan: grey pixels between the frames of the picture strip");
ABSL_FLAG(int, frame_width, 0, "plan: width of each picture frame; 0: the world's default");
ABSL_FLAG(int, frame_height, 0, "plan: height of each picture frame; 0: keep the aspect");

namespace symbolizer::cli {
namespace {

std::string Usage() {
  return absl::StrCat(
      "usage: symbolizer plan --domain FILE --problem FILE [--engine NAME] [--planner ADDR]\n"
      "                       [--format text|json] [--world NAME] [--goal TEXT]\n"
      "                       [--max_expansions N] [--max_generated N] [--max_memory_mb MB]\n"
      "                       [--time_limit S]\n"
      "                       [--engine_options k=v,...] [--backend ",
      Alternatives(GrounderBackends().Names()),
      "]\n"
      "                       [--quiet | --progress] [--progress_interval S]\n"
      "                       [--picture_strip FILE.png [--strip_columns N] [--strip_gap PX]]\n"
      "                       [--gif FILE.gif [--gif_delay_ms MS]] [--frame_width PX]\n"
      "                       [--sim ADDR ... --grounder ADDR]  (without --planner)\n"
      "Progress goes to stderr: one updating line on a terminal, a line every\n"
      "--progress_interval seconds otherwise, every event with --progress, none with --quiet.\n"
      "Engines and their options: `symbolizer engines`; worlds: `symbolizer worlds`.\n");
}

struct Reply {
  v1::PlanResponse response;
  std::string planner;  // address, or "embedded"
  int picture_frames = 0;
};

PlanPictureOptions PictureOptionsFromFlags() {
  PlanPictureOptions options;
  options.strip_path = absl::GetFlag(FLAGS_picture_strip);
  options.gif_path = absl::GetFlag(FLAGS_gif);
  options.strip_columns = absl::GetFlag(FLAGS_strip_columns);
  options.strip_gap = absl::GetFlag(FLAGS_strip_gap);
  options.gif_delay_ms = absl::GetFlag(FLAGS_gif_delay_ms);
  options.frame_width = absl::GetFlag(FLAGS_frame_width);
  options.frame_height = absl::GetFlag(FLAGS_frame_height);
  return options;
}

std::optional<ProgressPrinter> PrinterFromFlags() {
  if (absl::GetFlag(FLAGS_quiet)) return std::nullopt;
  ProgressPrinter::Mode mode = ProgressPrinter::Mode::kPeriodic;
  if (absl::GetFlag(FLAGS_progress)) {
    mode = ProgressPrinter::Mode::kEvery;
  } else if (isatty(fileno(stderr))) {
    mode = ProgressPrinter::Mode::kTerminal;
  }
  return ProgressPrinter(stderr, mode, absl::Seconds(absl::GetFlag(FLAGS_progress_interval)));
}

absl::StatusOr<v1::PlanRequest> BuildRequest() {
  const std::string domain_path = absl::GetFlag(FLAGS_domain);
  const std::string problem_path = absl::GetFlag(FLAGS_problem);
  if (problem_path.empty()) return absl::InvalidArgumentError("--problem FILE is required");
  v1::PlanRequest request;
  request.set_world(absl::GetFlag(FLAGS_world));
  request.set_world_options_json(absl::GetFlag(FLAGS_world_options));
  if (!domain_path.empty()) {
    SYM_ASSIGN_OR_RETURN(*request.mutable_domain_pddl(), ReadTextFile(domain_path, "domain"));
  } else if (request.world() == "pddl") {
    return absl::InvalidArgumentError("--domain FILE is required for the pddl world");
  }
  SYM_ASSIGN_OR_RETURN(*request.mutable_problem_pddl(), ReadTextFile(problem_path, "problem"));
  request.mutable_ground_observation()->set_value(absl::GetFlag(FLAGS_ground_observation));
  if (const std::string goal = absl::GetFlag(FLAGS_goal); !goal.empty())
    request.set_goal_text(goal);
  request.set_engine(absl::GetFlag(FLAGS_engine));
  SYM_ASSIGN_OR_RETURN(EngineOptions options, EngineOptionsFromFlags());
  for (const auto& [key, value] : options) (*request.mutable_engine_options())[key] = value;
  convert::ToProto(BudgetFromFlags(), request.mutable_budget());
  return request;
}

// Always the streaming RPC: progress while the search runs, the result last.
absl::StatusOr<v1::PlanResponse> Call(client::PlannerClient& client,
                                      const v1::PlanRequest& request) {
  std::optional<ProgressPrinter> printer = PrinterFromFlags();
  absl::StatusOr<v1::PlanResponse> response =
      client.PlanStream(request, DeadlineFromFlags(), [&printer](const SearchProgress& p) {
        if (!printer) return;
        printer->Update(p);
        if (!p.new_plan.empty()) {  // an anytime engine found a better plan
          std::fprintf(stderr, "\nplan %d: %zu steps (expanded %lld, %.2fs)\n", p.plans_found,
                       p.new_plan.size(), static_cast<long long>(p.expanded), p.elapsed_seconds);
        }
      });
  if (printer) printer->Finish();
  return response;
}

// Replays a solved plan in the simulator at `sim_address` and writes the pictures asked for.
// The plan belongs to the grounded problem the planner searched, so that is what is replayed.
absl::Status WritePictures(const std::string& sim_address, const v1::PlanRequest& request,
                           Reply& reply) {
  const PlanPictureOptions options = PictureOptionsFromFlags();
  const v1::PlanResponse& r = reply.response;
  if (!options.wanted() || r.outcome() != v1::OUTCOME_SOLVED) return absl::OkStatus();
  const TaskSpec spec{request.world().empty() ? "pddl" : request.world(), request.domain_pddl(),
                      r.problem().problem_pddl(), request.world_options_json()};
  std::vector<GroundAction> plan;
  for (const v1::Action& a : r.plan().actions()) plan.push_back(convert::FromProto(a));
  client::SimulatorClient simulator(ChannelTo(sim_address));
  SYM_ASSIGN_OR_RETURN(reply.picture_frames,
                       WritePlanPictures(simulator, spec, plan, options, DeadlineFromFlags()));
  return absl::OkStatus();
}

absl::StatusOr<Reply> Plan(const v1::PlanRequest& request) {
  Reply reply;
  const std::string address = absl::GetFlag(FLAGS_planner);
  const std::vector<std::string> sims = absl::GetFlag(FLAGS_sim);
  if (!address.empty()) {
    client::PlannerClient planner(ChannelTo(address));
    SYM_ASSIGN_OR_RETURN(reply.response, Call(planner, request));
    reply.planner = address;
    if (!sims.empty()) {
      SYM_RETURN_IF_ERROR(WritePictures(sims.front(), request, reply));
    } else if (PictureOptionsFromFlags().wanted() &&
               reply.response.outcome() == v1::OUTCOME_SOLVED) {
      // The planner does not say where its simulator is: render with a local one.
      SYM_ASSIGN_OR_RETURN(std::unique_ptr<server::EmbeddedServices> local,
                           server::EmbeddedServices::Start(server::EmbeddedOptions()));
      SYM_RETURN_IF_ERROR(WritePictures(local->simulator_address(), request, reply));
    }
    return reply;
  }
  server::EmbeddedOptions options;
  options.grounder = server::GrounderConfigFromFlags();
  // Running simulator replicas / grounder, if given, replace the local ones.
  options.sim_addresses = sims;
  options.grounder_address = absl::GetFlag(FLAGS_grounder);
  SYM_ASSIGN_OR_RETURN(std::unique_ptr<server::EmbeddedServices> services,
                       server::EmbeddedServices::Start(options));
  client::PlannerClient planner(ChannelTo(services->planner_address()));
  SYM_ASSIGN_OR_RETURN(reply.response, Call(planner, request));
  reply.planner = "embedded";
  SYM_RETURN_IF_ERROR(WritePictures(services->simulator_address(), request, reply));
  return reply;
}

std::string ActionText(const v1::Action& action) { return convert::FromProto(action).ToString(); }

void PrintJson(const Reply& reply) {
  const v1::PlanResponse& r = reply.response;
  nlohmann::json plan = nlohmann::json::array();
  for (const v1::Action& a : r.plan().actions()) plan.push_back(ActionText(a));
  nlohmann::json goal = nlohmann::json::array();
  for (const v1::Atom& a : r.problem().goal()) goal.push_back(convert::FromProto(a).ToString());
  const v1::SearchStats& s = r.stats();
  nlohmann::json lengths = nlohmann::json::array();
  for (const v1::PlanImprovement& p : r.improvements()) lengths.push_back(p.length());
  nlohmann::json out = {
      {"outcome", convert::OutcomeName(r.outcome())},
      {"plan", plan},
      {"plan_length", r.plan().actions_size()},
      {"plan_lengths_found", lengths},
      {"proven_optimal", r.proven_optimal()},
      {"validated", r.validated()},
      {"stats",
       {{"expanded", s.expanded()},
        {"generated", s.generated()},
        {"duplicates", s.duplicates()},
        {"pruned_by_novelty", s.pruned_by_novelty()},
        {"successor_calls", s.successor_calls()},
        {"stored_states", s.stored_states()},
        {"peak_memory_bytes", s.peak_memory_bytes()},
        {"search_seconds", s.search_seconds()},
        {"total_seconds", r.total_seconds()}}},
      {"grounding",
       {{"vlm_calls", r.grounding().vlm_calls()},
        {"cache_hits", r.grounding().cache_hits()},
        {"prompt_tokens", r.grounding().prompt_tokens()},
        {"completion_tokens", r.grounding().completion_tokens()}}},
      {"goal", goal},
      {"engine", absl::GetFlag(FLAGS_engine)},
      {"world", absl::GetFlag(FLAGS_world)},
      {"planner", reply.planner},
      {"warnings", std::vector<std::string>(r.warnings().begin(), r.warnings().end())},
  };
  std::cout << out.dump(2) << "\n";
}

void PrintText(const Reply& reply) {
  const v1::PlanResponse& r = reply.response;
  std::cout << "outcome: " << convert::OutcomeName(r.outcome()) << "\n";
  if (r.outcome() == v1::OUTCOME_SOLVED) {
    std::cout << "plan (" << r.plan().actions_size() << " steps):\n";
    int step = 1;
    for (const v1::Action& a : r.plan().actions()) {
      std::cout << absl::StrFormat("%4d. %s\n", step++, ActionText(a));
    }
    std::cout << "validated: " << (r.validated() ? "yes" : "NO") << "\n";
    std::vector<std::string> lengths;
    for (const v1::PlanImprovement& p : r.improvements())
      lengths.push_back(absl::StrCat(p.length()));
    std::cout << "plans found: " << lengths.size() << " (lengths " << absl::StrJoin(lengths, ", ")
              << "; the last is the one above), proven optimal: "
              << (r.proven_optimal() ? "yes" : "no") << "\n";
  }
  const v1::SearchStats& s = r.stats();
  std::cout << absl::StrFormat(
      "stats: expanded %d, generated %d, duplicates %d, successor calls %d, "
      "search %.3fs, total %.3fs\n",
      s.expanded(), s.generated(), s.duplicates(), s.successor_calls(), s.search_seconds(),
      r.total_seconds());
  std::cout << "engine: " << absl::GetFlag(FLAGS_engine) << ", planner: " << reply.planner << "\n";
  for (const std::string& w : r.warnings()) std::cout << "warning: " << w << "\n";
}

}  // namespace

int RunPlanCommand(int argc, char** argv) {
  if (int code = ParseCommandOrExit(argc, argv, "plan", Usage()); code >= 0) return code;
  const std::string format = absl::GetFlag(FLAGS_format);
  if (absl::Status s = CheckPlanPictureOptions(PictureOptionsFromFlags()); !s.ok()) {
    std::cerr << "symbolizer plan: " << s.message() << "\n";
    return 2;
  }
  absl::StatusOr<Reply> reply;
  absl::StatusOr<v1::PlanRequest> request = BuildRequest();
  if (request.ok()) reply = Plan(*request);
  const absl::Status status = request.ok() ? reply.status() : request.status();
  if (!status.ok()) {
    std::cerr << "symbolizer plan: "
              << WithFilePaths(std::string(status.message()), absl::GetFlag(FLAGS_domain),
                               absl::GetFlag(FLAGS_problem))
              << " [" << absl::StatusCodeToString(status.code()) << "]\n";
    return 2;
  }
  if (format == "json") {
    PrintJson(*reply);
  } else {
    PrintText(*reply);
  }
  if (PictureOptionsFromFlags().wanted() && !absl::GetFlag(FLAGS_quiet)) {
    const PlanPictureOptions pictures = PictureOptionsFromFlags();
    if (reply->picture_frames == 0) {
      std::cerr << "symbolizer plan: no plan, so no picture written\n";
    }
    for (const std::string& path : {pictures.strip_path, pictures.gif_path}) {
      if (reply->picture_frames > 0 && !path.empty()) {
        std::cerr << "wrote " << path << " (" << reply->picture_frames << " frames)\n";
      }
    }
  }
  // A plan the simulator's replay rejects is not a plan a robot should run.
  const bool solved = reply->response.outcome() == v1::OUTCOME_SOLVED;
  if (solved && !reply->response.validated()) {
    std::cerr << "symbolizer plan: the plan did not validate when replayed in the simulator\n";
    return 1;
  }
  return solved ? 0 : 1;
}

}  // namespace symbolizer::cli
