#include "client/eval/execution_eval.h"

#include <algorithm>
#include <iostream>
#include <map>
#include <memory>
#include <tuple>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/channel.h"
#include "client/eval/plot.h"
#include "client/execution_client.h"
#include "client/remote_simulator.h"
#include "client/robot_run.h"
#include "core/util/file_io.h"
#include "core/util/status_macros.h"
#include "proto/convert/convert.h"
#include "server/embedded/embedded_services.h"

namespace symbolizer::eval {
namespace {

// The robots' seed for one instance: the run's seed and the instance's name (FNV-1a), so a
// subset of a suite sees the same disturbances as the whole suite.
uint64_t RobotSeed(uint64_t seed, const Instance& instance) {
  uint64_t h = 0xcbf29ce484222325ULL ^ seed;
  for (unsigned char c : absl::StrCat(instance.suite, "/", instance.name)) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

v1::StartSession StartFor(const Instance& instance, const ExecutionEvalConfig& config) {
  v1::StartSession start;
  convert::ToProto(PlanRequestFor(instance, config.run), config.run.budget, start.mutable_plan());
  v1::MonitorOptions* monitor = start.mutable_monitor();
  monitor->set_compare(v1::ATOM_SCOPE_RELEVANT);
  convert::ToProto(config.run.budget, monitor->mutable_replan_budget());
  monitor->mutable_max_looks()->set_value(config.max_looks);
  monitor->mutable_look_margin()->set_value(config.look_margin);
  return start;
}

// Opens one session for `instance` and runs it open loop and closed loop; appends both rows.
void RunBoth(const Instance& instance, const std::string& planner, SimulatorPort& world,
             const ExecutionEvalConfig& config, double disturbance, double noise,
             std::vector<ExecutionRun>& out) {
  ExecutionRun open;
  open.suite = instance.suite;
  open.group = instance.group;
  open.name = instance.name;
  open.disturbance = disturbance;
  open.noise = noise;
  ExecutionRun closed = open;
  closed.closed_loop = true;
  auto record = [&](const absl::Status& status) {
    for (ExecutionRun* r : {&open, &closed}) {
      if (!status.ok() && r->error.empty() && r->status.empty()) {
        r->error = std::string(status.message());
      }
    }
    out.push_back(std::move(open));
    out.push_back(std::move(closed));
  };
  const Deadline deadline = InstanceDeadline(config.run);
  client::Disturbances rates;
  rates.slip = rates.knock = disturbance;
  const uint64_t seed = RobotSeed(config.seed, instance);

  client::ExecutionClient session(client::MakeChannel(planner), deadline);
  absl::StatusOr<v1::ExecuteResponse> opened = session.Open(StartFor(instance, config));
  if (!opened.ok()) return record(opened.status());
  open.first_plan_seconds = closed.first_plan_seconds = opened->initial().stats().search_seconds();
  if (opened->status() != v1::SESSION_STATUS_RUNNING) {
    // No plan to execute: both loops end where they start.
    open.status = closed.status = v1::SessionStatus_Name(opened->status());
    open.reason = closed.reason = opened->reason();
    absl::StatusOr<std::unique_ptr<client::SimulatedRobot>> robot =
        client::SimulatedRobot::Create(world, instance.spec, rates, seed, deadline);
    if (!robot.ok()) return record(robot.status());
    open.success = closed.success = (*robot)->GoalHolds();
    return record(absl::OkStatus());
  }
  for (ExecutionRun* r : {&open, &closed}) {
    absl::StatusOr<std::unique_ptr<client::SimulatedRobot>> robot =
        client::SimulatedRobot::Create(world, instance.spec, rates, seed, deadline);
    if (!robot.ok()) {
      r->error = std::string(robot.status().message());
      continue;
    }
    absl::StatusOr<client::RunResult> run =
        r->closed_loop ? client::RunClosedLoop(session, *opened, **robot, deadline, nullptr)
                       : client::RunOpenLoop(opened->plan(), **robot, deadline, nullptr);
    if (!run.ok()) {
      r->error = std::string(run.status().message());
      continue;
    }
    r->success = run->goal_truly_holds;
    r->executed = run->executed;
    r->looks = run->looks;
    r->replans = run->replans;
    r->replan_seconds = run->replan_seconds;
    if (r->closed_loop) {
      r->status = v1::SessionStatus_Name(run->status);
      r->reason = run->reason;
    }
  }
  record(absl::OkStatus());
}

double Mean(double sum, int n) { return n == 0 ? 0 : sum / n; }

// The rows of one (suite, disturbance, noise) cell, open and closed loop.
struct Cell {
  int instances = 0;
  int successes[2] = {0, 0};
  double executed[2] = {0, 0};
  int replans = 0;  // closed loop
  int looks = 0;
  double replan_seconds = 0;
  double first_plan_seconds = 0;
  int errors = 0;
};

using CellKey = std::tuple<std::string, double, double>;

// The cells in first-seen suite order, then by disturbance and noise.
std::vector<std::pair<CellKey, Cell>> Cells(const std::vector<ExecutionRun>& runs) {
  std::vector<std::string> suites;
  for (const ExecutionRun& r : runs) {
    if (std::find(suites.begin(), suites.end(), r.suite) == suites.end()) suites.push_back(r.suite);
  }
  std::map<CellKey, Cell> cells;
  for (const ExecutionRun& r : runs) {
    Cell& c = cells[{r.suite, r.disturbance, r.noise}];
    const int loop = r.closed_loop ? 1 : 0;
    if (!r.closed_loop) {
      ++c.instances;
      c.first_plan_seconds += r.first_plan_seconds;
    } else {
      c.replans += r.replans;
      c.looks += r.looks;
      c.replan_seconds += r.replan_seconds;
    }
    c.successes[loop] += r.success ? 1 : 0;
    c.executed[loop] += r.executed;
    c.errors += r.error.empty() ? 0 : 1;
  }
  std::vector<std::pair<CellKey, Cell>> ordered;
  for (const std::string& suite : suites) {
    for (const auto& [key, cell] : cells) {
      if (std::get<0>(key) == suite) ordered.emplace_back(key, cell);
    }
  }
  return ordered;
}

std::string Rate(int k, int n) { return absl::StrFormat("%.2f (%d/%d)", Mean(k, n), k, n); }

}  // namespace

absl::StatusOr<std::vector<ExecutionRun>> RunExecutionEval(const std::vector<Instance>& instances,
                                                           const ExecutionEvalConfig& config) {
  std::vector<ExecutionRun> runs;
  for (double noise : config.noise_rates) {
    for (double disturbance : config.disturbances) {
      // Services of their own per setting: the grounder's looks start afresh, so every setting
      // grounds each first observation as the others do.
      server::EmbeddedOptions options;
      options.grounder.backend = noise > 0 ? "noisy" : "oracle";
      options.grounder.noise.drop_atom_rate = options.grounder.noise.spurious_atom_rate = noise;
      options.grounder.noise.seed = config.seed;
      options.grounder.noise.fresh_looks = true;
      SYM_ASSIGN_OR_RETURN(std::unique_ptr<server::EmbeddedServices> services,
                           server::EmbeddedServices::Start(options));
      SYM_ASSIGN_OR_RETURN(std::unique_ptr<client::RemoteSimulator> world,
                           client::RemoteSimulator::Connect({services->simulator_address()}));
      for (const Instance& instance : instances) {
        RunBoth(instance, services->planner_address(), *world, config, disturbance, noise, runs);
        for (auto r = runs.end() - 2; r != runs.end(); ++r) {
          std::cerr << absl::StrFormat(
              "%-16s %-28s dist %.2f noise %.2f %-6s %s  actions %3d  replans %2d%s\n", r->suite,
              r->name, r->disturbance, r->noise, r->closed_loop ? "closed" : "open",
              r->success ? "SUCCESS" : "FAILED ", r->executed, r->replans,
              !r->error.empty()    ? absl::StrCat("  (error: ", r->error, ")")
              : !r->reason.empty() ? absl::StrCat("  (", r->status, ": ", r->reason, ")")
                                   : "");
        }
      }
    }
  }
  return runs;
}

nlohmann::json ExecutionRunJson(const ExecutionRun& r) {
  return {{"suite", r.suite},
          {"group", r.group},
          {"name", r.name},
          {"disturbance", r.disturbance},
          {"noise", r.noise},
          {"loop", r.closed_loop ? "closed" : "open"},
          {"success", r.success},
          {"error", r.error},
          {"status", r.status},
          {"reason", r.reason},
          {"actions_executed", r.executed},
          {"looks", r.looks},
          {"replans", r.replans},
          {"replan_seconds", r.replan_seconds},
          {"first_plan_seconds", r.first_plan_seconds}};
}

std::string ExecutionMarkdown(const std::vector<ExecutionRun>& runs, const RunInfo& info) {
  std::string out = "# Execution: open loop vs closed loop\n\n";
  absl::StrAppend(&out, "Command: `", info.command, "`\n\nConfiguration: `",
                  info.configuration.dump(), "`\n\nVersions: `", Versions().dump(),
                  "`\n\nWall time: ", absl::StrFormat("%.1f", info.wall_seconds), " s\n\n");
  absl::StrAppend(
      &out,
      "Success: the goal truly holds in the robot's world at the end. Disturbance: slip and knock "
      "rate per step; noise: the noisy grounder's rate (drop = spurious). Both loops execute the "
      "same first plan on robots with the same seed. Closed looks: observations reported (more "
      "than one per action where the session asked to look again). Replan ms: mean search time of "
      "one replan; "
      "first plan ms: mean search time of the first plan.\n\n",
      "| suite | disturbance | noise | instances | open success | closed success | open actions "
      "| closed actions | closed looks | closed replans | replan ms | first plan ms | errors |\n",
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const auto& [key, c] : Cells(runs)) {
    const auto& [suite, disturbance, noise] = key;
    absl::StrAppend(
        &out,
        absl::StrFormat(
            "| %s | %.2f | %.2f | %d | %s | %s | %.1f | %.1f | %.1f | %.2f | %s | %.2f | %d |\n",
            suite, disturbance, noise, c.instances, Rate(c.successes[0], c.instances),
            Rate(c.successes[1], c.instances), Mean(c.executed[0], c.instances),
            Mean(c.executed[1], c.instances), Mean(c.looks, c.instances),
            Mean(c.replans, c.instances),
            c.replans == 0 ? std::string("-")
                           : absl::StrFormat("%.2f", 1e3 * c.replan_seconds / c.replans),
            1e3 * Mean(c.first_plan_seconds, c.instances), c.errors));
  }
  return out;
}

absl::Status WriteExecutionReport(const std::string& out_dir, const std::vector<ExecutionRun>& runs,
                                  const RunInfo& info) {
  nlohmann::json rows = nlohmann::json::array();
  for (const ExecutionRun& r : runs) rows.push_back(ExecutionRunJson(r));
  SYM_RETURN_IF_ERROR(
      WriteResultsAndMarkdown(out_dir, info, std::move(rows), ExecutionMarkdown(runs, info)));

  // Success against one setting with the other at its first value: open and closed per suite.
  const std::vector<std::pair<CellKey, Cell>> cells = Cells(runs);
  if (cells.empty()) return absl::OkStatus();
  const double first_disturbance = std::get<1>(cells.front().first);
  const double first_noise = std::get<2>(cells.front().first);
  for (const bool by_noise : {false, true}) {
    Chart chart;
    chart.title =
        by_noise ? "Execution success vs grounding noise" : "Execution success vs disturbance rate";
    chart.x_label = by_noise ? absl::StrFormat("noise rate (disturbance %.2f)", first_disturbance)
                             : absl::StrFormat("slip = knock rate (noise %.2f)", first_noise);
    chart.y_label = "success rate";
    std::map<std::string, Series> series;
    std::vector<std::string> order;
    for (const auto& [key, c] : cells) {
      const auto& [suite, disturbance, noise] = key;
      if ((by_noise ? disturbance : noise) != (by_noise ? first_disturbance : first_noise))
        continue;
      for (int loop = 0; loop < 2; ++loop) {
        const std::string name = absl::StrCat(suite, loop == 0 ? " open" : " closed");
        if (!series.count(name)) order.push_back(name);
        series[name].name = name;
        series[name].points.emplace_back(by_noise ? noise : disturbance,
                                         Mean(c.successes[loop], c.instances));
      }
    }
    for (const std::string& name : order) chart.series.push_back(std::move(series[name]));
    SYM_ASSIGN_OR_RETURN(std::string png, DrawChartPng(chart));
    SYM_RETURN_IF_ERROR(WriteFile(
        out_dir + (by_noise ? "/success_vs_noise.png" : "/success_vs_disturbance.png"), png));
  }
  return absl::OkStatus();
}

}  // namespace symbolizer::eval
