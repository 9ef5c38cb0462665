// The public face of the search engines: a budget, statistics, an outcome, and one entry point
// that runs an engine chosen by name. Engines see the world only through a SuccessorGenerator.
// "No plan" and "budget exhausted" are outcomes, not errors: a non-OK status means the search
// itself could not run (bad engine name or options, successor transport failure).
#ifndef SYMBOLIZER_CORE_SEARCH_SEARCH_H_
#define SYMBOLIZER_CORE_SEARCH_SEARCH_H_

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "absl/types/span.h"
#include "core/registry/options.h"
#include "core/successor/successor_generator.h"
#include "core/task/task.h"
#include "core/util/call_context.h"
#include "core/util/deadline.h"

namespace symbolizer {

// Limits; a value <= 0 (or InfiniteDuration) means unlimited.
struct Budget {
  int64_t max_expansions = 0;
  int64_t max_generated = 0;
  int64_t max_successor_calls = 0;
  absl::Duration max_time = absl::InfiniteDuration();
  // Memory of the search's own data structures (SearchStats::peak_memory_bytes), checked with
  // the clock; exceeding it ends the search with kBudgetExhausted.
  int64_t max_memory_bytes = 0;

  // This budget with its memory bound lowered to `bytes` when that is tighter (`bytes` <= 0:
  // unchanged): how a service holds every request to its own bound.
  Budget WithMemoryAtMost(int64_t bytes) const {
    Budget b = *this;
    if (bytes > 0 && (b.max_memory_bytes <= 0 || b.max_memory_bytes > bytes)) {
      b.max_memory_bytes = bytes;
    }
    return b;
  }
};

enum class SearchOutcome {
  kSolved,
  kUnsolvable,       // the reachable space (as the engine explores it) has no goal
  kBudgetExhausted,  // an expansion / generation / successor-call limit was hit
  kTimeLimit,        // wall-time budget or deadline
  kCancelled,
  kIncomplete,  // an incomplete engine (IW, SIW) exhausted its space without a plan
};
const char* SearchOutcomeName(SearchOutcome outcome);  // "SOLVED", "UNSOLVABLE", ...

struct SearchStats {
  int64_t expanded = 0;
  int64_t generated = 0;
  int64_t duplicates = 0;
  int64_t pruned_by_novelty = 0;
  int64_t successor_calls = 0;
  int64_t stored_states = 0;
  int64_t peak_memory_bytes = 0;  // of the search's own data structures
  double search_seconds = 0;
};

// One plan found by the search, in the order found; each shorter than the one before.
struct PlanImprovement {
  int length = 0;
  int64_t expanded = 0;  // expansions when it was found
  double seconds = 0;    // since the search started
};

struct SearchResult {
  SearchOutcome outcome = SearchOutcome::kUnsolvable;
  // Action ids of the task's action space. Set when solved, and when an anytime search with a
  // plan was cancelled.
  std::vector<ActionId> plan;
  SearchStats stats;
  // With a plan: every plan found, the last one being `plan` (anytime engines find several;
  // the others one).
  std::vector<PlanImprovement> improvements;
  // With a plan: no shorter plan exists (an exhaustive bounded search, bfs, blind A*, or an
  // empty plan proved it).
  bool proven_optimal = false;
};

struct SearchProgress {
  int64_t expanded = 0;
  int64_t generated = 0;
  int best_goal_count = 0;  // fewest unsatisfied goal literals seen so far
  double elapsed_seconds = 0;
  int plans_found = 0;       // anytime engines: plans found so far
  int best_plan_length = 0;  // the shortest of them, when plans_found > 0
  // Set only on the event announcing a better plan (anytime engines): that plan.
  std::vector<GroundAction> new_plan = {};
};

// A caller-supplied heuristic, for engines that take one (`gbfs-custom`): one estimate per
// state of `task` (lower is closer to the goal), e.g. a model's guess of the steps left. It may
// fail (a remote model is unreachable, say); the search then fails with that status, except
// CANCELLED / DEADLINE_EXCEEDED caused by the search's own flag or deadline, which are outcomes.
class StateEvaluator {
 public:
  virtual ~StateEvaluator() = default;
  // Fills `values` with one estimate >= 0 per state, in order.
  virtual absl::Status Evaluate(const TaskInfo& task, absl::Span<const StateView> states,
                                std::vector<int64_t>& values) = 0;
};

struct SearchControl {
  Budget budget;
  Deadline deadline = Deadline::Infinite();
  const CancellationFlag* cancel = nullptr;
  // The request this search serves, named in the calls made for it (see CallContext).
  std::string request_id;
  // Called from the searching thread about every `progress_interval`.
  std::function<void(const SearchProgress&)> on_progress;
  absl::Duration progress_interval = absl::Milliseconds(250);
  // Borrowed; used only by engines that take a caller's heuristic (gbfs-custom).
  StateEvaluator* evaluator = nullptr;

  // What the simulator and grounder calls made for this search take.
  CallContext call() const { return CallContext(deadline, request_id); }
};

// `control` with its search stopping a little before the deadline (a tenth of what is left, at
// most a second), so the caller still receives the outcome (TIME_LIMIT) and the search's
// figures instead of a bare DEADLINE_EXCEEDED: what Plan and every replan search with.
SearchControl LeavingTimeToAnswer(const SearchControl& control);

// Engine options as name -> value text, e.g. {"width", "2"}.
using EngineOptions = std::map<std::string, std::string>;

struct EngineInfo {
  std::string name;
  std::string description;    // one line, shown by `symbolizer engines`
  OptionSchema options = {};  // what the engine accepts (DescribeComponent prints it)
};

// The engine used when none is named: `anytime` (a first plan fast, then shorter ones). The
// paper's engine is `symbolizer`; the evaluation names it explicitly.
inline constexpr char kDefaultEngine[] = "anytime";

// Every engine, sorted by name.
std::vector<EngineInfo> ListEngines();

// Runs engine `name` on `task` (its initial state and goal), drawing successors from
// `successors`. INVALID_ARGUMENT for an unknown engine or bad options.
absl::StatusOr<SearchResult> RunSearch(const std::string& name, const EngineOptions& options,
                                       const TaskInfo& task, SuccessorGenerator& successors,
                                       const SearchControl& control);

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_SEARCH_SEARCH_H_
