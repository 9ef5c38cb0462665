// The planning suites of the evaluation: named lists of instances over the registered worlds and
// a data folder (the /work/shared/data layout: pddlgym/, viplan/, prodg/). Every suite reads its
// problems from that folder (ViPlan's: every split folder there), so any split of the same format
// can be evaluated; only a suite whose folder is missing falls back to its world's built-in
// examples (the kitchen has no data format and always does). A suite is built fresh each run.
// The suites are entries of one registry (SuiteRegistry, filled in suites.cc), from which the
// eval usage's listing and the unknown-suite error are generated.
#ifndef SYMBOLIZER_CLIENT_EVAL_SUITES_H_
#define SYMBOLIZER_CLIENT_EVAL_SUITES_H_

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/registry/registry.h"
#include "core/task/observation.h"
#include "core/task/task.h"
#include "sim/world/world.h"

namespace symbolizer::eval {

struct Instance {
  std::string suite;  // e.g. "sprite-blocks"
  std::string name;   // e.g. "problem3"
  std::string group;  // row of the paper-shaped tables, e.g. "ProDG Blocks", "PDDLGym Hanoi"
  TaskSpec spec;      // the TRUE task: success is judged by replaying in it
  // ProDG only: the image plus the ground truth read from the problem file (the image itself
  // carries no truth), and the natural-language instruction to ground the goal from.
  std::optional<Observation> observation;
  std::string goal_text;
  std::string engine;  // when the protocol fixes the engine (ProDG: astar); empty: the run's
};

struct SuiteOptions {
  std::string data_dir;   // the shared data folder
  int max_instances = 0;  // per suite; 0: all
};

// One suite, shaped like every registry entry (name, doc, option schema, factory): the factory
// builds the suite's instances from the data folder and the worlds. No suite has options yet.
struct SuiteEntry {
  using Factory = std::function<absl::StatusOr<std::vector<Instance>>(
      const Options&, const SuiteOptions&, const sim::WorldRegistry&)>;
  std::string name;
  std::string doc;  // one line, shown by the eval usage
  OptionSchema options;
  Factory make;
  int report_rank = 0;  // the suite's place in reports: the order of registration
};
const RegistryOf<SuiteEntry>& SuiteRegistry();

// The suite names, in report order ("dev" runs all of them).
std::vector<std::string> SuiteNames();
// One line per suite, in report order: name and doc (for usages).
std::string SuiteListing();

// INVALID_ARGUMENT for an unknown suite name (listing the known ones); NOT_FOUND when a suite's
// folder is present but its domain file is not (ProDG: when its folders are missing). A suite over
// a world this build lacks is empty (the report says so) rather than an error, so `dev` still runs
// the rest.
absl::StatusOr<std::vector<Instance>> BuildSuite(const std::string& name,
                                                 const SuiteOptions& options,
                                                 const sim::WorldRegistry& registry);

// ProDG: problems/problemN.pddl with observations/problemN.jpg and instructions/problemN.txt of
// each domain folder under `prodg_dir` (blocksworld, cooking, hanoi), world "pddl".
absl::StatusOr<std::vector<Instance>> ProdgInstances(const std::string& prodg_dir,
                                                     int max_per_domain);

}  // namespace symbolizer::eval

#endif  // SYMBOLIZER_CLIENT_EVAL_SUITES_H_
