// Evaluation reports: markdown tables shaped like the paper's (Table 4: success with the
// ground-truth action model, ProDG and custom domains; Table 5: without an action model, against
// the baselines; Table 6: ViPlan by split), the full per-suite columns (success rate, mean plan
// length, time, expansions, VLM calls), the noise sweep (success vs grounding F1), PNG plots, and
// the exact command, configuration and versions that produced them.
#ifndef SYMBOLIZER_CLIENT_EVAL_REPORT_H_
#define SYMBOLIZER_CLIENT_EVAL_REPORT_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "client/eval/runner.h"
#include "core/eval/grounding_metrics.h"
#include "nlohmann/json.hpp"

namespace symbolizer::eval {

struct RunInfo {
  std::string command;           // the exact command line
  nlohmann::json configuration;  // engine, budget, grounder, suites, data folder, ...
  double wall_seconds = 0;
};

// Compiler, library and project versions (and the git commit the build was configured at).
nlohmann::json Versions();

nlohmann::json ResultJson(const InstanceResult& r);

// The planning tables (one run, all suites).
std::string PlanningMarkdown(const std::vector<InstanceResult>& results, const RunInfo& info);
// The noise sweep: one row per (suite, rate) with success and grounding F1.
std::string SweepMarkdown(const std::vector<InstanceResult>& results, const RunInfo& info);

// Tables 1-3 in the paper's shape for `eval grounding`: one line per domain (ProDG folders map to
// the paper's ProDG rows), this run's F1 (strict and lenient, macro over instances) beside every
// paper column, hosted-VLM cells marked as such.
std::string GroundingPaperMarkdown(const std::vector<DomainSummary>& summaries);

// Makes `out_dir` (its parent must exist) and writes results.json (the command, configuration,
// versions, wall time and `rows`) and report.md (`markdown`): what every eval report starts with.
absl::Status WriteResultsAndMarkdown(const std::string& out_dir, const RunInfo& info,
                                     nlohmann::json rows, const std::string& markdown);

// Writes into `out_dir`: report.md, results.json, and the plots search_time_vs_size.png and (for
// a sweep, i.e. results with more than one noise rate) noise_sweep.png.
absl::Status WriteReport(const std::string& out_dir, const std::vector<InstanceResult>& results,
                         const RunInfo& info, bool sweep);

}  // namespace symbolizer::eval

#endif  // SYMBOLIZER_CLIENT_EVAL_REPORT_H_
