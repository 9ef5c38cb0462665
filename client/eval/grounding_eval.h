// `eval grounding`: grounds every observation of a folder in ProDG layout (per domain:
// domain.pddl, problems/<stem>.pddl, observations/<stem>.{jpg,jpeg,png,txt},
// instructions/<stem>.txt) with a chosen grounder (oracle, noisy or a VLM) and scores objects,
// atoms and goal literals against the problem files with core/eval's strict and lenient F1,
// averaged per domain.
#ifndef SYMBOLIZER_CLIENT_EVAL_GROUNDING_EVAL_H_
#define SYMBOLIZER_CLIENT_EVAL_GROUNDING_EVAL_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "client/eval/report.h"
#include "core/eval/grounding_metrics.h"
#include "core/grounding/grounder.h"
#include "core/grounding/grounder_config.h"
#include "core/task/observation.h"
#include "core/task/vocabulary.h"
#include "nlohmann/json.hpp"

namespace symbolizer::eval {

struct GroundingCase {
  std::string stem;         // "problem3"
  Observation observation;  // image or text, with the problem file's truth (for the oracle)
  std::string instruction;  // empty when the folder has none
};

struct GroundingDomain {
  std::string name;  // folder name, e.g. "blocksworld"
  std::string dir;
  Vocabulary vocabulary;
  std::vector<GroundingCase> cases;
};

// `dir` is one domain folder (it has domain.pddl), a folder of domain folders, or a data folder
// with prodg/ inside. `only`: domain folder names to keep (empty: all). NOT_FOUND when no domain
// is found, INVALID_ARGUMENT for unparsable PDDL.
absl::StatusOr<std::vector<GroundingDomain>> LoadGroundingData(const std::string& dir,
                                                               const std::vector<std::string>& only,
                                                               int max_per_domain);

struct GroundingEvalConfig {
  GrounderConfig grounder;
  double instance_deadline_seconds = 0;  // per instance; 0: none
};

struct GroundingInstanceResult {
  InstanceScore score;
  GroundingUsage usage;
  std::string error;  // grounding failed: scored as an empty prediction
  std::vector<std::string> diagnostics;
};

struct GroundingEvalResult {
  std::vector<GroundingInstanceResult> instances;
  std::vector<DomainSummary> summaries;
  GroundingUsage usage;  // summed
  int errors = 0;
};

// Bad grounder settings are errors; a failed instance is recorded (error) and scored as empty.
// VLM: in-context examples come from --examples or, when only --num-examples is given, from the
// query's own domain folder, and never from the query's own problem.
absl::StatusOr<GroundingEvalResult> RunGroundingEval(const std::vector<GroundingDomain>& data,
                                                     const GroundingEvalConfig& config);

std::string GroundingEvalMarkdown(const GroundingEvalResult& result, const RunInfo& info);
nlohmann::json GroundingEvalJson(const GroundingEvalResult& result, const RunInfo& info);
// report.md and results.json in `out_dir`.
absl::Status WriteGroundingReport(const std::string& out_dir, const GroundingEvalResult& result,
                                  const RunInfo& info);

}  // namespace symbolizer::eval

#endif  // SYMBOLIZER_CLIENT_EVAL_GROUNDING_EVAL_H_
