// The shape every search engine shares: Initialize() once, then Step() (one batch of
// expansions) until done. The driver (RunEngine) owns the loop, so budgets, the deadline,
// cancellation and progress are handled in one place and checked between steps; the clock is
// read only every `clock_check_interval` expansions (or every step when batches are large),
// because a clock read costs about 1.7 us on the machines we run on.
#ifndef SYMBOLIZER_CORE_SEARCH_ENGINE_H_
#define SYMBOLIZER_CORE_SEARCH_ENGINE_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/registry/registry.h"
#include "core/search/search.h"
#include "core/search/state_registry.h"

namespace symbolizer::search {

// Per-node information kept beside the registry (16 bytes).
struct Node {
  StateId parent = kNoState;
  ActionId action = 0;
  uint32_t g = 0;
  uint32_t h : 24 = 0;
  uint32_t closed : 1 = 0;
};
static_assert(sizeof(Node) == 16);

// What an engine needs to run.
struct EngineEnv {
  const TaskInfo& task;
  SuccessorGenerator& successors;
  const SearchControl& control;
};

class Engine {
 public:
  explicit Engine(const EngineEnv& env);
  virtual ~Engine() = default;
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  // Called once before the first Step.
  virtual absl::Status Initialize() = 0;
  // One unit of work; sets Finish(...) when the search is over.
  virtual absl::Status Step() = 0;
  // Bytes held by the engine's data structures now.
  virtual size_t MemoryBytes() const = 0;
  // States stored by the engine now.
  virtual int64_t StoredStates() const = 0;

  bool done() const { return done_; }
  SearchOutcome outcome() const { return outcome_; }
  std::vector<ActionId>& plan() { return plan_; }
  SearchStats& stats() { return stats_; }
  int best_goal_count() const { return best_goal_count_; }
  // Anytime engines: every better plan so far (plan() holds the last); RunEngine streams each
  // one as it appears, and a search that ends on a budget with a plan is solved.
  const std::vector<PlanImprovement>& improvements() const { return improvements_; }
  // Valid when solved: no shorter plan exists.
  bool proven_optimal() const { return proven_optimal_; }

  // Upper bound on states per Expand call: the engine's batch option when set, else the
  // generator's preferred batch; capped by what is left of the expansion budget.
  size_t MaxBatch() const;
  // States per Expand call regardless of the generator's preference (0: its preference). A
  // best-first engine expands the k best open nodes before it sees their children, so its run
  // depends on k, never on the generator or the replicas behind it.
  void set_batch(size_t k) { batch_ = k; }

 protected:
  void Finish(SearchOutcome outcome) {
    done_ = true;
    outcome_ = outcome;
  }
  // Unsatisfied goal literals of a packed state (popcounts over goal masks). The build does
  // not target the popcnt instruction (a library call per word instead, ~6 % of a 40-block
  // search), so the count uses it when the CPU has it, chosen once per engine.
  int GoalCount(const uint64_t* bits) const {
    return has_popcnt_ ? GoalCountPopcnt(bits) : GoalCountPortable(bits);
  }
  void NoteGoalCount(int h) {
    if (h < best_goal_count_) best_goal_count_ = h;
  }
  void set_proven_optimal() { proven_optimal_ = true; }
  std::vector<PlanImprovement>& mutable_improvements() { return improvements_; }
  int num_goals() const { return num_goals_; }
  size_t words() const { return words_; }
  const TaskInfo& task() const { return env_.task; }

  // Expands `states` (expanded += size, successor_calls += 1, generated += successors) into
  // result(), checking the generator's answer is well formed.
  absl::Status ExpandBatch(absl::Span<const StateView> states);
  const ExpandResult& result() const { return result_; }

  // Plan from the root to `id` through the parent pointers in `nodes`.
  static std::vector<ActionId> ExtractPlan(const ChunkedVector<Node>& nodes, StateId id);

  EngineEnv env_;
  SearchStats stats_;

 private:
  size_t words_;
  int num_goals_ = 0;
  std::vector<uint32_t> goal_words_;  // words of the state holding goal atoms
  std::vector<uint64_t> goal_pos_;    // per goal word: atoms that must be true
  std::vector<uint64_t> goal_neg_;    // per goal word: atoms that must be false
  bool has_popcnt_ = false;
  int GoalCountPortable(const uint64_t* bits) const;
  int GoalCountPopcnt(const uint64_t* bits) const;
  int best_goal_count_ = 0;
  ExpandResult result_;
  bool done_ = false;
  SearchOutcome outcome_ = SearchOutcome::kUnsolvable;
  std::vector<ActionId> plan_;
  std::vector<PlanImprovement> improvements_;
  bool proven_optimal_ = false;
  size_t batch_ = 0;
};

// Runs `engine` to completion under env.control (budget, deadline, cancellation, progress).
absl::StatusOr<SearchResult> RunEngine(Engine& engine, const EngineEnv& env);

// The engines by name (search.cc lists them): each engine file registers its entries (name,
// one-line doc, option schema, factory) from a Register function that list calls. Built once;
// thread-safe.
using Engines = Registry<Engine, const EngineEnv&>;
const Engines& EngineRegistry();

// novelty_memory_mb: the cap on an engine's novelty tables, and its value in bytes.
inline constexpr int64_t kDefaultNoveltyMemoryMb = 512;
OptionSpec NoveltyMemoryOption();
size_t NoveltyBytes(const Options& options);
// `spec` without a default: Int reads 0 unless the option is given (see Options::Given).
OptionSpec WithoutDefault(OptionSpec spec);

}  // namespace symbolizer::search

#endif  // SYMBOLIZER_CORE_SEARCH_ENGINE_H_
