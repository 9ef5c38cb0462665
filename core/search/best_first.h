// One best-first engine, configured by the tuple of evaluators its open list is ordered by
// (lexicographically, first in first out among equal keys), where the goal is tested, whether
// states reached on a shorter path are reopened, a bound on plan length and the batch. The
// named engines gbfs, astar, symbolizer, gbfs-novelty, bfws and gbfs-custom are configurations
// of it (engines_best_first.cc, engine_custom_heuristic.cc); anytime chains some.
#ifndef SYMBOLIZER_CORE_SEARCH_BEST_FIRST_H_
#define SYMBOLIZER_CORE_SEARCH_BEST_FIRST_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "core/search/engine.h"
#include "core/search/evaluator.h"

namespace symbolizer::search {

inline constexpr uint32_t kNoBound = 0xffffffffu;

struct BestFirstConfig {
  std::vector<EvaluatorPtr> key;  // at most 3, most significant first
  // Test the goal when a state is generated (greedy engines: one expansion sooner) rather than
  // when it is expanded (A*: the first goal expanded is the cheapest under an admissible h).
  bool goal_at_generation = false;
  bool reopen = false;  // a stored state reached on a shorter path is opened again
  // A reopened state always gets a lower key than it had (A*: f = g + w * h with h a function
  // of the state), so it is expanded before any older entry of it comes up, and those are
  // told stale by its closed flag alone: open-list entries need not keep g.
  bool reopened_key_is_lower = false;
  // Only plans of at most `bound` steps: a child deeper than that, or at that depth and not a
  // goal, is dropped. Under a bound the engine always reopens: otherwise a state first reached
  // too deep would hide the plans through it, and "no plan within the bound" would be wrong.
  uint32_t bound = kNoBound;
  size_t batch = 0;  // states per Expand call; 0: the generator's preference
  // The first goal expanded is a shortest plan (blind A*: states leave in order of g).
  bool first_goal_optimal = false;
};

std::unique_ptr<Engine> MakeBestFirst(const EngineEnv& env, BestFirstConfig config);

// The options of BestFirstConfig's bound and batch (no default: unbounded, the generator's).
OptionSpec BoundOption();
OptionSpec BatchOption();

// The configurations anytime chains (engines_best_first.cc): BFWS (`reopen`: the run will
// have a bound, so a reopened state keeps its first novelty rank), and weighted A* on `h`
// (`blind`: h is 0, so the first goal expanded is a shortest plan).
BestFirstConfig BfwsConfig(const TaskInfo& task, int width, size_t novelty_bytes, bool reopen);
BestFirstConfig AstarConfig(EvaluatorPtr h, uint64_t weight, bool blind);

}  // namespace symbolizer::search

#endif  // SYMBOLIZER_CORE_SEARCH_BEST_FIRST_H_
