// Running planning instances through the real pipeline (core/planner: ground -> compile the
// grounded problem in the simulator -> search -> validate on the grounded problem) and judging
// them honestly: success means the plan, replayed in the world from the TRUE initial state,
// reaches the TRUE goal. Also the grounding F1 of what the planner planned with, and per-suite
// summaries (the columns of the paper-shaped tables).
#ifndef SYMBOLIZER_CLIENT_EVAL_RUNNER_H_
#define SYMBOLIZER_CLIENT_EVAL_RUNNER_H_

#include <map>
#include <string>
#include <vector>

#include "client/eval/metrics.h"
#include "client/eval/suites.h"
#include "core/grounding/grounder.h"
#include "core/grounding/grounder_config.h"
#include "core/planner/planner.h"
#include "core/search/search.h"
#include "core/successor/simulator_port.h"

namespace symbolizer::eval {

struct RunConfig {
  // The paper's engine (not kDefaultEngine: the evaluation reproduces the paper), unless the
  // instance fixes one (ProDG: astar).
  std::string engine = "symbolizer";
  EngineOptions engine_options;
  Budget budget;                         // per instance
  double instance_deadline_seconds = 0;  // whole pipeline per instance; 0: none
  GrounderConfig grounder;               // recorded in the report
  double noise_rate = 0;                 // the sweep's rate for this run (noisy backend)
  std::string method = "symbolizer";     // recorded; baselines.h sets its own
  StateEvaluator* evaluator = nullptr;   // passed to the search (vlm-heuristic: gbfs-custom)
};

struct InstanceResult {
  std::string suite, group, name, world, engine;
  std::string method = "symbolizer";  // symbolizer | vlm-plan | vlm-heuristic
  int size = 0;  // objects in the true task (the x axis of "search time vs problem size")
  double noise_rate = 0;
  std::string error;  // the pipeline failed (bad grounded problem, transport, ...): a failure
  SearchOutcome outcome = SearchOutcome::kUnsolvable;
  bool valid_on_generated = false;  // the planner's own replay on the grounded problem
  bool success = false;             // the plan reaches the true goal from the true start
  std::string failure;              // why not
  int plan_length = 0;
  SearchStats stats;
  double total_seconds = 0;
  GroundingUsage usage;
  MatchCounts objects, atoms, goal;  // grounded vs true
};

// A result naming `instance` (suite, group, name, world), for `method`; the rest to be filled.
InstanceResult ResultFor(const Instance& instance, const std::string& method);

// What the planner is asked for `instance`: its observation and goal text (ProDG) or its true
// problem rendered and grounded, with the instance's engine or else the run's.
PlanRequest PlanRequestFor(const Instance& instance, const RunConfig& config);

// The time one instance may take (config.instance_deadline_seconds; <= 0: unbounded).
Deadline InstanceDeadline(const RunConfig& config);

// The success check of every method: replays `plan` in the true task and records
// `success` / `failure` in `r`, or `error` when the replay itself could not run. When the
// world completes the task's :init (Reset's completed_problem_pddl), the plan must also reach
// the goal when replayed on that completed problem in the `pddl` world.
void JudgeByReplay(SimulatorPort& simulator, const TaskSpec& truth,
                   const std::vector<GroundAction>& plan, const Deadline& deadline,
                   InstanceResult& r);

// Never fails: every problem is recorded in the result (error / failure).
InstanceResult RunInstance(const Instance& instance, Grounder& grounder, SimulatorPort& simulator,
                           const RunConfig& config);

struct Summary {
  std::string key;  // suite or group name
  int instances = 0;
  int successes = 0;
  int valid_on_generated = 0;
  int errors = 0;
  double mean_plan_length = 0;  // over successes
  double mean_seconds = 0;      // whole pipeline per instance
  double mean_search_seconds = 0;
  double mean_expanded = 0;
  int64_t vlm_calls = 0;
  double atoms_f1 = 0;  // micro, grounded init vs true init
  double objects_f1 = 0;
  double goal_f1 = 0;

  double success_rate() const { return instances == 0 ? 0 : double(successes) / instances; }
};

// Summaries keyed by `key_of(result)`, in first-seen order.
std::vector<Summary> Summarize(const std::vector<InstanceResult>& results,
                               const std::string& (*key_of)(const InstanceResult&));
const std::string& SuiteKey(const InstanceResult& r);
const std::string& GroupKey(const InstanceResult& r);

}  // namespace symbolizer::eval

#endif  // SYMBOLIZER_CLIENT_EVAL_RUNNER_H_
