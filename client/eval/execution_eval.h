// `eval execution`: open loop against closed loop on the same instances, in the same run. For
// each noise rate of the noisy grounder (fresh noise per look, as a camera's frames have) and
// each disturbance rate (slip = knock = rate) the three services run embedded (as `symbolizer
// execute` runs them); for each instance, one ExecutionService session is opened, its first plan is
// executed blindly on one simulated robot (open loop) and the session is driven to its end on a
// second robot with the same seed (closed loop), both through client/robot_run. Success means the
// goal truly holds in the robot's world.
#ifndef SYMBOLIZER_CLIENT_EVAL_EXECUTION_EVAL_H_
#define SYMBOLIZER_CLIENT_EVAL_EXECUTION_EVAL_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "client/eval/report.h"
#include "client/eval/runner.h"
#include "client/eval/suites.h"
#include "nlohmann/json.hpp"

namespace symbolizer::eval {

struct ExecutionEvalConfig {
  RunConfig run;  // engine, budget (first plan and each replan), instance deadline
  std::vector<double> disturbances = {0};  // slip = knock = rate per step
  std::vector<double> noise_rates = {0};   // noisy grounder, drop = spurious = rate
  uint64_t seed = 0;                       // robots and grounder
  int max_looks = 7;                       // MonitorOptions of the closed loop
  int look_margin = 3;
};

// One execution of one instance at one setting.
struct ExecutionRun {
  std::string suite, group, name;
  double disturbance = 0, noise = 0;
  bool closed_loop = false;
  std::string error;     // the run could not be carried out (counts as a failure)
  bool success = false;  // the goal truly holds in the robot's world at the end
  std::string status;    // the session's final status (closed loop)
  std::string reason;
  int executed = 0;  // actions executed
  int looks = 0;     // observations reported (closed loop)
  int replans = 0;
  double replan_seconds = 0;      // search time of all replans
  double first_plan_seconds = 0;  // search time of the first plan
};

// Never fails on an instance: what went wrong is recorded in its rows. Errors are for the
// services themselves (a port that cannot be bound, a bad grounder config).
absl::StatusOr<std::vector<ExecutionRun>> RunExecutionEval(const std::vector<Instance>& instances,
                                                           const ExecutionEvalConfig& config);

nlohmann::json ExecutionRunJson(const ExecutionRun& r);
// One row per (suite, disturbance, noise): success, actions, replans and replanning time, open
// and closed loop side by side.
std::string ExecutionMarkdown(const std::vector<ExecutionRun>& runs, const RunInfo& info);
// report.md, results.json, success_vs_disturbance.png and success_vs_noise.png in `out_dir`.
absl::Status WriteExecutionReport(const std::string& out_dir, const std::vector<ExecutionRun>& runs,
                                  const RunInfo& info);

}  // namespace symbolizer::eval

#endif  // SYMBOLIZER_CLIENT_EVAL_EXECUTION_EVAL_H_
