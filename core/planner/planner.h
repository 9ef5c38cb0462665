// The planning pipeline, transport-free: ground the observation (or take the symbolic start),
// ground the goal, compile the grounded problem in the simulator, search through the
// simulator's successors, and validate the plan by replaying it with Step. The planner service,
// the embedded CLI and the evaluation harness all call this one class.
#ifndef SYMBOLIZER_CORE_PLANNER_PLANNER_H_
#define SYMBOLIZER_CORE_PLANNER_PLANNER_H_

#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/grounding/grounder.h"
#include "core/search/search.h"
#include "core/successor/simulator_port.h"

namespace symbolizer {

struct PlanRequest {
  std::string world = "pddl";
  std::string world_options_json;
  std::string domain_pddl;  // may be empty for worlds with a built-in domain

  // The start, one of:
  //  - problem_pddl: a scene description. With ground_observation (the default) the simulator
  //    renders its initial state and the grounder grounds that observation, as a robot would;
  //    otherwise it is planned as given.
  //  - observation: an image or text from the client; objects and atoms are grounded from it.
  //  - objects + init: a symbolic state.
  std::string problem_pddl;
  bool ground_observation = true;
  std::optional<Observation> observation;
  std::vector<Object> objects;
  std::vector<Atom> init;

  // The goal, one of: literals; text to ground; or (neither) the problem's own goal.
  std::vector<Atom> goal;
  std::string goal_text;

  std::string engine = kDefaultEngine;
  EngineOptions engine_options;
  // Fill PlanResult::trajectory (large for long plans).
  bool include_trajectory = false;
};

struct PlanResult {
  SearchOutcome outcome = SearchOutcome::kUnsolvable;
  std::vector<GroundAction> plan;
  SearchStats stats;
  // When solved: every plan the search found (the last is `plan`), and whether it is optimal.
  std::vector<PlanImprovement> improvements;
  bool proven_optimal = false;
  // The problem that was planned (after grounding).
  std::vector<Object> objects;
  std::vector<Atom> init;
  std::vector<Atom> goal;
  std::string problem_pddl;
  // True when the plan was replayed step by step in the simulator and reached the goal.
  bool validated = false;
  // With include_trajectory: the atoms after each step of the validation replay.
  std::vector<std::vector<Atom>> trajectory;
  GroundingUsage grounding;
  double total_seconds = 0;
  // What may explain a surprising outcome, one sentence each (not errors: the plan stands).
  std::vector<std::string> warnings;
};

class Planner {
 public:
  // Borrows both; they must outlive the planner. Thread-safe if they are.
  Planner(SimulatorPort& simulator, Grounder& grounder);

  // A non-OK status for failures of the call (bad input, transport); "no plan" is an outcome.
  absl::StatusOr<PlanResult> Plan(const PlanRequest& request, const SearchControl& control);

 private:
  SimulatorPort& simulator_;
  Grounder& grounder_;
};

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_PLANNER_PLANNER_H_
