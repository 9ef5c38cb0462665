// The heuristics a best-first engine's `heuristic` option names. A new heuristic is an
// Evaluator in a file of its own with a Register function, declared and called here.
#include <memory>

#include "core/search/evaluator.h"

namespace symbolizer::search {

void RegisterGoalCountHeuristics(Heuristics& heuristics);  // evaluators.cc

const Heuristics& HeuristicRegistry() {
  static const Heuristics* const heuristics = [] {
    auto* h = new Heuristics("heuristic");
    RegisterGoalCountHeuristics(*h);
    return h;
  }();
  return *heuristics;
}

}  // namespace symbolizer::search
