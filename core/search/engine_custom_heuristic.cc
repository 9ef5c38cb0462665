// gbfs-custom: greedy best-first search ordered by a caller-supplied StateEvaluator
// (SearchControl::evaluator), ties by goal count, then first in, first out. The goal is tested
// at generation, so a goal state is never sent to the evaluator, and the new children of one
// expansion batch go to the evaluator in one Evaluate call (an expensive evaluator, such as a
// VLM, sees as few and as large batches as the search allows). No reopening: it is greedy.
// Without an evaluator the estimate is the goal count (so generic callers can run it too).
#include <memory>

#include "core/search/best_first.h"

namespace symbolizer::search {

void RegisterCustomHeuristicEngine(Engines& engines) {
  engines.Add({"gbfs-custom",
               "greedy best-first on a caller-supplied state evaluator (e.g. a VLM's estimate; "
               "the eval's vlm-heuristic baseline), ties by goal count; without one, goal count",
               {},
               [](const Options&, const EngineEnv& env) -> absl::StatusOr<std::unique_ptr<Engine>> {
                 BestFirstConfig c;
                 EvaluatorPtr h = GoalCountEvaluator();
                 if (env.control.evaluator != nullptr) {
                   c.key = {CallerEvaluator(env.control.evaluator), h};
                 } else {
                   c.key = {h};
                 }
                 c.goal_at_generation = true;
                 return MakeBestFirst(env, std::move(c));
               }});
}

}  // namespace symbolizer::search
