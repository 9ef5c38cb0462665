// The baselines of the paper's Table 5, run through the grounding service's VLM providers
// (core/grounding/vlm: the same wire formats, reply cache and retries as grounding):
//   vlm-plan:      direct VLM planning. The model gets the scene (the world's rendering of the
//                  true initial state, or the ProDG image), the goal and the domain's actions and
//                  answers a whole plan in one structured-output call.
//   vlm-heuristic: the Symbolizer pipeline (grounding, the simulator's successors) with the
//                  search engine gbfs-custom ordered by the model's estimate of the steps from
//                  each state to the goal.
// Success is judged like Symbolizer's: the plan, replayed in the world from the TRUE initial
// state, reaches the TRUE goal. A wrong plan is a failure; an unusable reply (not JSON, no
// plan) or a transport failure is the instance's error.
#ifndef SYMBOLIZER_CLIENT_EVAL_BASELINES_H_
#define SYMBOLIZER_CLIENT_EVAL_BASELINES_H_

#include <string>
#include <vector>

#include "client/eval/runner.h"
#include "client/eval/suites.h"
#include "core/grounding/grounder.h"
#include "core/grounding/vlm/vlm_client.h"
#include "core/successor/simulator_port.h"

namespace symbolizer::eval {

inline constexpr char kMethodSymbolizer[] = "symbolizer";
inline constexpr char kMethodVlmPlan[] = "vlm-plan";
inline constexpr char kMethodVlmHeuristic[] = "vlm-heuristic";

// The method names `eval planning --baseline` accepts, Symbolizer first.
std::vector<std::string> PlanningMethods();

// Never fails: errors are recorded in the result.
InstanceResult RunVlmPlanInstance(const Instance& instance, vlm::VlmClient& client,
                                  SimulatorPort& simulator, const RunConfig& config);
InstanceResult RunVlmHeuristicInstance(const Instance& instance, Grounder& grounder,
                                       vlm::VlmClient& client, SimulatorPort& simulator,
                                       const RunConfig& config);

}  // namespace symbolizer::eval

#endif  // SYMBOLIZER_CLIENT_EVAL_BASELINES_H_
