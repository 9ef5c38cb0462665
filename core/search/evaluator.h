// Evaluators: one integer per generated state, lower is better. A best-first engine orders its
// open list by a tuple of them (see best_first.h): gbfs is (goal count), A* (g + w * h, h), the
// paper's symbolizer (g + goal count, g, novelty rank), BFWS (novelty rank partitioned by goal
// count, goal count). Heuristics (the h an engine option names) are evaluators in a registry
// of their own, so a new one is one file plus its registration line (heuristics.cc).
#ifndef SYMBOLIZER_CORE_SEARCH_EVALUATOR_H_
#define SYMBOLIZER_CORE_SEARCH_EVALUATOR_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "absl/status/status.h"
#include "absl/types/span.h"
#include "core/registry/registry.h"
#include "core/search/search.h"
#include "core/search/state_registry.h"

namespace symbolizer::search {

// A state as evaluators see it: what the engine knows of a generated state (or the root), and
// the same of its parent.
struct EvalState {
  StateId id = kNoState;  // the id the state has (or gets) in the engine's registry
  const uint64_t* bits = nullptr;
  uint32_t g = 0;
  uint32_t goal_count = 0;            // unsatisfied goal literals
  const EvalState* parent = nullptr;  // null for the root
};

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  // The value of a newly generated state or the root.
  virtual uint64_t Evaluate(const EvalState& s) = 0;
  // The value of a stored state reached again on a shorter path (s.g is the new g).
  virtual uint64_t Reevaluate(const EvalState& s) { return Evaluate(s); }
  // Whether the engine must call Expanded for every state it expands (before its successors
  // are generated); `parent` is the state's parent id in `states` (kNoState for the root).
  virtual bool observes_expansions() const { return false; }
  virtual void Expanded(const uint64_t* /*bits*/, StateId /*parent*/,
                        const StateRegistry& /*states*/) {}
  // Batched evaluators (a caller's model) are not asked per state: after each expansion step
  // the engine hands every new state of the step to EvaluateBatch at once. The root is never
  // evaluated by them (it is expanded first anyway); Evaluate gives 0.
  virtual bool batched() const { return false; }
  virtual absl::Status EvaluateBatch(const TaskInfo& /*task*/,
                                     absl::Span<const StateView> /*states*/,
                                     std::vector<uint64_t>& /*values*/) {
    return absl::UnimplementedError("not a batched evaluator");
  }
  virtual size_t MemoryBytes() const { return 0; }
};
using EvaluatorPtr = std::shared_ptr<Evaluator>;

// Built-in evaluators (evaluators.cc).
std::unique_ptr<Evaluator> GoalCountEvaluator();  // unsatisfied goal literals
std::unique_ptr<Evaluator> BlindEvaluator();      // 0
std::unique_ptr<Evaluator> GEvaluator();          // steps from the root
// sum of weight * term.
std::unique_ptr<Evaluator> SumEvaluator(std::vector<std::pair<EvaluatorPtr, uint64_t>> terms);
// Larger values of `e` first: kMaxKeyPart - min(e, kMaxKeyPart).
std::unique_ptr<Evaluator> LargerFirstEvaluator(EvaluatorPtr e);
// A caller's StateEvaluator (a VLM's estimate, say), batched; it must give one value >= 0 per
// state.
std::unique_ptr<Evaluator> CallerEvaluator(StateEvaluator* evaluator);

// Novelty ranks (novelty_evaluators.cc): 1 (a new atom), 2 (a new pair), max_width + 1.
enum class NoveltyRecord {
  kOnGeneration,  // every generated novel state's tuples (IW, BFWS, gbfs-novelty)
  kOnExpansion,   // the expanded states' tuples (the paper's symbolizer engine)
};
struct NoveltyParams {
  size_t num_atoms = 0;
  int width = 2;
  size_t memory_bytes = 0;
  NoveltyRecord record = NoveltyRecord::kOnGeneration;
  // kOnGeneration: a reopened state keeps its first rank (a byte per state, so only engines
  // that reopen ask for it). Otherwise, and always with kOnExpansion, a reopened state is
  // ranked again against the table, without being recorded.
  bool remember_ranks = false;
};
std::unique_ptr<Evaluator> NoveltyEvaluator(const NoveltyParams& params);
// One table per value of `partition` (a stateless evaluator, e.g. goal count), sharing the
// memory cap over `num_partitions` expected values; recorded on generation.
std::unique_ptr<Evaluator> PartitionedNoveltyEvaluator(const NoveltyParams& params,
                                                       EvaluatorPtr partition,
                                                       size_t num_partitions);

// Each value is clamped to this in an open-list key (21 bits, see PackKey).
inline constexpr uint64_t kMaxKeyPart = (uint64_t{1} << 21) - 1;

// Heuristics by name (heuristics.cc): what `heuristic=NAME` selects in the best-first engines.
using Heuristics = Registry<Evaluator, const TaskInfo&>;
const Heuristics& HeuristicRegistry();  // built once, thread-safe

}  // namespace symbolizer::search

#endif  // SYMBOLIZER_CORE_SEARCH_EVALUATOR_H_
