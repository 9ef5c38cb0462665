#include "client/cli/execute_command.h"

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "client/channel.h"
#include "client/cli/flags.h"
#include "client/execution_client.h"
#include "client/remote_simulator.h"
#include "client/robot_run.h"
#include "client/simulated_robot.h"
#include "core/image/image_codec.h"
#include "core/util/file_io.h"
#include "core/util/status_macros.h"
#include "opencv2/imgproc.hpp"
#include "proto/convert/convert.h"
#include "server/embedded/embedded_services.h"
#include "server/grounding/grounder_flags.h"
#include "sim/render/gif.h"

ABSL_FLAG(std::string, disturbances, "",
          "execute: disturbance rates per step, e.g. slip=0.1,knock=0.05,noise=0.02");
ABSL_FLAG(std::string, grounding, "oracle",
          "execute: grounder of the embedded services: oracle, noisy:RATE, or vlm (--vlm_* flags)");
ABSL_FLAG(uint64_t, seed, 0, "execute: seed of the disturbance model and of the noisy grounder");
ABSL_FLAG(std::string, compare, "relevant",
          "execute: atoms compared with the prediction: all or relevant");
ABSL_FLAG(int, max_replans, 10, "execute: most replans in the session");
ABSL_FLAG(int, max_looks, 7,
          "execute: most looks at one state before the session believes what it sees (1: the "
          "first look decides)");
ABSL_FLAG(int, look_margin, 3, "execute: looks by which every atom must be settled");
ABSL_FLAG(bool, open_loop, false,
          "execute: run the first plan blindly (no reports, no replans), for comparison");
ABSL_DECLARE_FLAG(std::string, gif);
ABSL_DECLARE_FLAG(int, gif_delay_ms);

namespace symbolizer::cli {
namespace {

constexpr const char* kUsage =
    "usage: symbolizer execute --world W --problem FILE [--domain FILE]\n"
    "           [--disturbances slip=R,knock=R,noise=R] [--grounding oracle|noisy:RATE|vlm]\n"
    "           [--seed S] [--compare all|relevant] [--max_replans N] [--max_looks N]\n"
    "           [--look_margin N] [--open_loop]\n"
    "           [--gif FILE.gif]\n"
    "           [--engine E] [--max_expansions N] [--time_limit S] [--planner ADDR [--sim ADDR]]\n";

absl::StatusOr<GrounderConfig> GrounderFromFlags() {
  GrounderConfig config = server::GrounderConfigFromFlags();
  const std::string grounding = absl::GetFlag(FLAGS_grounding);
  config.noise.seed = absl::GetFlag(FLAGS_seed);
  if (grounding == "oracle") {
    config.backend = "oracle";
  } else if (grounding == "vlm") {
    config.backend = "vlm";
  } else if (grounding.rfind("noisy:", 0) == 0) {
    double rate = 0;
    if (!absl::SimpleAtod(grounding.substr(6), &rate) || rate < 0 || rate > 1) {
      return absl::InvalidArgumentError("--grounding noisy:RATE needs a RATE in [0, 1]");
    }
    config.backend = "noisy";
    config.noise.drop_atom_rate = rate;
    config.noise.spurious_atom_rate = rate;
    config.noise.fresh_looks = true;  // every look at the robot's scene is a new camera frame
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat("--grounding: '", grounding, "' (oracle, noisy:RATE, vlm)"));
  }
  return config;
}

std::string Atoms(const google::protobuf::RepeatedPtrField<v1::Atom>& atoms) {
  std::vector<std::string> text;
  for (const v1::Atom& a : atoms) text.push_back(convert::FromProto(a).ToString());
  return absl::StrJoin(text, " ");
}

void PrintStep(size_t step, const GroundAction& action,
               const client::SimulatedRobot::Executed& done, const std::string& noise) {
  std::cout << "step " << step << ": " << action.ToString()
            << (done.applied || !done.disturbance.empty() ? "" : " (not applicable)");
  if (!done.disturbance.empty()) std::cout << "  [" << done.disturbance << "]";
  if (!noise.empty()) std::cout << "  [" << noise << "]";
  std::cout << "\n";
}

// The true trajectory's frames; a replanned step gets a red border.
class Film {
 public:
  explicit Film(bool wanted) : wanted_(wanted) {}
  absl::Status Add(const Observation& seen, bool replanned) {
    if (!wanted_) return absl::OkStatus();
    if (!seen.has_image()) {
      return absl::InvalidArgumentError("--gif needs a world that renders images");
    }
    SYM_ASSIGN_OR_RETURN(cv::Mat frame, image::DecodeImage(seen.image));
    if (replanned) {
      cv::rectangle(frame, cv::Rect(0, 0, frame.cols, frame.rows), cv::Scalar(0, 0, 255),
                    std::max(3, frame.cols / 40));
    }
    frames_.push_back(std::move(frame));
    return absl::OkStatus();
  }
  absl::Status Write(const std::string& path, int delay_ms) const {
    if (!wanted_) return absl::OkStatus();
    sim::render::GifOptions options;
    options.delay_ms = delay_ms;
    SYM_ASSIGN_OR_RETURN(std::string gif, sim::render::EncodeGif(frames_, options));
    return WriteFile(path, gif);
  }

 private:
  bool wanted_;
  std::vector<cv::Mat> frames_;
};

absl::StatusOr<int> Execute() {
  const std::string problem_path = absl::GetFlag(FLAGS_problem);
  if (problem_path.empty()) return absl::InvalidArgumentError("--problem is required");
  const std::string domain_path = absl::GetFlag(FLAGS_domain);
  SYM_ASSIGN_OR_RETURN(std::string problem, ReadFile(problem_path));
  std::string domain;
  if (!domain_path.empty()) {
    SYM_ASSIGN_OR_RETURN(domain, ReadFile(domain_path));
  }
  SYM_ASSIGN_OR_RETURN(client::Disturbances disturbances,
                       client::ParseDisturbances(absl::GetFlag(FLAGS_disturbances)));
  SYM_ASSIGN_OR_RETURN(GrounderConfig grounder, GrounderFromFlags());
  const std::string compare = absl::GetFlag(FLAGS_compare);
  if (compare != "all" && compare != "relevant") {
    return absl::InvalidArgumentError("--compare: all or relevant");
  }
  const TaskSpec spec{absl::GetFlag(FLAGS_world), domain, problem,
                      absl::GetFlag(FLAGS_world_options)};
  const Deadline deadline = DeadlineFromFlags();

  // The services: a running planner, or all three in-process. The robot's world always lives
  // in a simulator of its own task.
  server::EmbeddedOptions options;
  options.grounder = grounder;
  options.sim_addresses = absl::GetFlag(FLAGS_sim);
  options.grounder_address = absl::GetFlag(FLAGS_grounder);
  SYM_ASSIGN_OR_RETURN(std::unique_ptr<server::EmbeddedServices> services,
                       server::EmbeddedServices::Start(options));
  const std::string planner = absl::GetFlag(FLAGS_planner).empty() ? services->planner_address()
                                                                   : absl::GetFlag(FLAGS_planner);
  SYM_ASSIGN_OR_RETURN(std::unique_ptr<client::RemoteSimulator> world,
                       client::RemoteSimulator::Connect({services->simulator_address()}));
  SYM_ASSIGN_OR_RETURN(std::unique_ptr<client::SimulatedRobot> robot,
                       client::SimulatedRobot::Create(*world, spec, disturbances,
                                                      absl::GetFlag(FLAGS_seed), deadline));

  v1::StartSession start;
  v1::PlanRequest* plan = start.mutable_plan();
  plan->set_world(spec.world);
  plan->set_domain_pddl(spec.domain_pddl);
  plan->set_problem_pddl(spec.problem_pddl);
  plan->set_world_options_json(spec.options_json);
  plan->set_engine(absl::GetFlag(FLAGS_engine));
  SYM_ASSIGN_OR_RETURN(EngineOptions engine_options, EngineOptionsFromFlags());
  for (const auto& [k, v] : engine_options) (*plan->mutable_engine_options())[k] = v;
  convert::ToProto(BudgetFromFlags(), plan->mutable_budget());
  start.mutable_monitor()->set_compare(compare == "all" ? v1::ATOM_SCOPE_ALL
                                                        : v1::ATOM_SCOPE_RELEVANT);
  start.mutable_monitor()->mutable_max_replans()->set_value(absl::GetFlag(FLAGS_max_replans));
  start.mutable_monitor()->mutable_replan_budget()->CopyFrom(plan->budget());
  start.mutable_monitor()->mutable_max_looks()->set_value(absl::GetFlag(FLAGS_max_looks));
  start.mutable_monitor()->mutable_look_margin()->set_value(absl::GetFlag(FLAGS_look_margin));

  const std::string gif_path = absl::GetFlag(FLAGS_gif);
  Film film(!gif_path.empty());
  client::ExecutionClient session(ChannelTo(planner), deadline);
  SYM_ASSIGN_OR_RETURN(v1::ExecuteResponse response, session.Open(start));
  std::cout << "planner: " << (absl::GetFlag(FLAGS_planner).empty() ? "embedded" : planner)
            << "\nplan: " << response.plan().actions_size() << " actions ("
            << convert::OutcomeName(response.initial().outcome()) << ", "
            << response.initial().stats().expanded() << " expanded, "
            << response.initial().stats().search_seconds() * 1e3 << " ms search)\n";
  SYM_ASSIGN_OR_RETURN(Observation first, robot->Observe(deadline, nullptr));
  SYM_RETURN_IF_ERROR(film.Add(first, false));
  auto print = [&](const client::RunStep& step) -> absl::Status {
    const v1::ExecuteResponse* r = step.response;
    const bool acted = !step.action.name.empty();  // else a look at the start, before acting
    if (step.look == 0) {
      PrintStep(step.step, step.action, step.executed, step.noise);
    } else {
      std::cout << (acted ? "  look " : "start: look ") << step.look + 1
                << (step.noise.empty() ? "" : "  [") << step.noise
                << (step.noise.empty() ? "" : "]") << "\n";
    }
    if (r != nullptr && r->look_again()) {
      if (step.look == 0) std::cout << "  the look does not match the prediction: looking again\n";
      return absl::OkStatus();
    }
    if (r != nullptr && r->divergence().missing_size() + r->divergence().unexpected_size() > 0) {
      std::cout << "  divergence: missing " << Atoms(r->divergence().missing()) << " | unexpected "
                << Atoms(r->divergence().unexpected()) << "\n";
    }
    if (r != nullptr && r->replanned()) {
      std::cout << "  replanned (" << convert::OutcomeName(r->replan().outcome()) << ", "
                << r->replan().stats().search_seconds() * 1e3
                << " ms): " << r->plan().actions_size() << " actions left\n";
    }
    return acted ? film.Add(*step.seen, r != nullptr && r->replanned()) : absl::OkStatus();
  };
  client::RunResult run;
  if (absl::GetFlag(FLAGS_open_loop) && response.status() == v1::SESSION_STATUS_RUNNING) {
    // The first plan, executed blindly: what a controller without monitoring does.
    SYM_ASSIGN_OR_RETURN(run, client::RunOpenLoop(response.plan(), *robot, deadline, print));
    SYM_ASSIGN_OR_RETURN(response, session.Stop("open loop: the plan was executed blindly"));
    run.status = response.status();
    run.reason = response.reason();
  } else {
    SYM_ASSIGN_OR_RETURN(run, client::RunClosedLoop(session, response, *robot, deadline, print));
  }
  std::cout << "outcome: " << v1::SessionStatus_Name(run.status)
            << (run.reason.empty() ? "" : absl::StrCat(" (", run.reason, ")"))
            << "\nactions executed: " << run.executed << ", replans: " << run.replans
            << "\ngoal truly holds: " << (run.goal_truly_holds ? "yes" : "no") << "\n";
  SYM_RETURN_IF_ERROR(film.Write(gif_path, absl::GetFlag(FLAGS_gif_delay_ms)));
  if (!gif_path.empty()) std::cout << "gif: " << gif_path << "\n";
  return run.goal_truly_holds ? 0 : 1;
}

}  // namespace

int RunExecuteCommand(int argc, char** argv) {
  bool help = false;
  absl::StatusOr<std::vector<std::string>> positional = ParseCommandFlags(argc, argv, &help);
  if (help) {
    std::cout << kUsage;
    return 0;
  }
  absl::StatusOr<int> code = positional.ok() ? Execute() : absl::StatusOr<int>(positional.status());
  if (!code.ok()) {
    std::cerr << "symbolizer execute: "
              << WithFilePaths(std::string(code.status().message()), absl::GetFlag(FLAGS_domain),
                               absl::GetFlag(FLAGS_problem))
              << "\n";
    return 2;
  }
  return *code;
}

}  // namespace symbolizer::cli
