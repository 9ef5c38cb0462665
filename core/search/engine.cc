#include "core/search/engine.h"

#include <algorithm>
#include <chrono>
#include <map>

#include "absl/strings/str_cat.h"

namespace symbolizer::search {

Engine::Engine(const EngineEnv& env) : env_(env), words_(env.task.words_per_state()) {
  // Goal literals grouped by state word, so the goal count is a few popcounts.
  std::map<uint32_t, std::pair<uint64_t, uint64_t>> by_word;
  for (const GoalLiteral& g : env.task.goal) {
    if (g.atom >= env.task.atoms.size()) continue;  // checked by RunSearch
    auto& masks = by_word[g.atom >> 6];
    (g.positive ? masks.first : masks.second) |= uint64_t{1} << (g.atom & 63);
  }
  for (const auto& [word, masks] : by_word) {
    goal_words_.push_back(word);
    goal_pos_.push_back(masks.first);
    goal_neg_.push_back(masks.second);
    num_goals_ += __builtin_popcountll(masks.first) + __builtin_popcountll(masks.second);
  }
  best_goal_count_ = num_goals_;
  result_.Clear(words_);
#if defined(__x86_64__)
  has_popcnt_ = __builtin_cpu_supports("popcnt");
#endif
}

// One body, compiled twice: for any CPU, and (inlined into a popcnt-target function) with the
// popcnt instruction.
[[gnu::always_inline]] static inline int CountUnsatisfied(const std::vector<uint32_t>& words,
                                                          const std::vector<uint64_t>& pos,
                                                          const std::vector<uint64_t>& neg,
                                                          const uint64_t* bits) {
  int n = 0;
  for (size_t i = 0; i < words.size(); ++i) {
    const size_t w = words[i];
    n += __builtin_popcountll(pos[i] & ~bits[w]) + __builtin_popcountll(neg[i] & bits[w]);
  }
  return n;
}

int Engine::GoalCountPortable(const uint64_t* bits) const {
  return CountUnsatisfied(goal_words_, goal_pos_, goal_neg_, bits);
}

#if defined(__x86_64__)
__attribute__((target("popcnt")))
#endif
int Engine::GoalCountPopcnt(const uint64_t* bits) const {
  return CountUnsatisfied(goal_words_, goal_pos_, goal_neg_, bits);
}

size_t Engine::MaxBatch() const {
  size_t batch = batch_ > 0 ? batch_ : std::max<size_t>(1, env_.successors.preferred_batch());
  const int64_t max_exp = env_.control.budget.max_expansions;
  if (max_exp > 0) {
    const int64_t left = std::max<int64_t>(1, max_exp - stats_.expanded);
    batch = std::min<size_t>(batch, static_cast<size_t>(left));
  }
  return batch;
}

absl::Status Engine::ExpandBatch(absl::Span<const StateView> states) {
  ++stats_.successor_calls;
  stats_.expanded += static_cast<int64_t>(states.size());
  result_.Clear(words_);
  absl::Status status = env_.successors.Expand(states, result_);
  if (!status.ok()) return status;
  const size_t n = result_.num_successors();
  if (result_.num_parents() != states.size() || result_.words_per_state != words_ ||
      result_.bits.size() != n * words_ || result_.begin.back() != n ||
      (!result_.snapshots.empty() && result_.snapshots.size() != n)) {
    return absl::InternalError(
        absl::StrCat("successor generator returned a malformed batch: ", result_.num_parents(),
                     " parents for ", states.size(), " states, ", result_.words_per_state,
                     " words per state (want ", words_, ")"));
  }
  const size_t num_actions = env_.task.actions.size();
  for (size_t i = 0; i < n; ++i) {
    if (result_.action[i] >= num_actions) {
      return absl::InternalError(absl::StrCat("successor generator returned action id ",
                                              result_.action[i], " outside the action space (",
                                              num_actions, " actions)"));
    }
  }
  stats_.generated += static_cast<int64_t>(n);
  return absl::OkStatus();
}

std::vector<ActionId> Engine::ExtractPlan(const ChunkedVector<Node>& nodes, StateId id) {
  std::vector<ActionId> plan;
  while (id != kNoState && nodes[id].parent != kNoState) {
    plan.push_back(nodes[id].action);
    id = nodes[id].parent;
  }
  std::reverse(plan.begin(), plan.end());
  return plan;
}

absl::StatusOr<SearchResult> RunEngine(Engine& engine, const EngineEnv& env) {
  using Clock = std::chrono::steady_clock;
  const SearchControl& control = env.control;
  const Clock::time_point start = Clock::now();
  const absl::Duration max_time = control.budget.max_time;
  const Deadline deadline = max_time <= absl::ZeroDuration()
                                ? control.deadline
                                : control.deadline.Min(Deadline::In(max_time));
  const Clock::time_point deadline_at = deadline.time_point();
  const bool has_deadline = !deadline.infinite();
  const auto progress_every = absl::ToChronoNanoseconds(control.progress_interval);
  Clock::time_point next_progress = start + progress_every;
  // Expansions between clock reads: cheap for in-process search, every step when each call is
  // a large (remote) batch anyway.
  const int64_t clock_every = env.successors.preferred_batch() > 1 ? 1 : 256;
  int64_t next_clock_at = 0;
  int64_t peak_memory = 0;
  const Budget& budget = control.budget;
  SearchStats& stats = engine.stats();

  auto sample_memory = [&] {
    peak_memory = std::max<int64_t>(peak_memory, static_cast<int64_t>(engine.MemoryBytes()));
  };
  auto progress = [&](double seconds) {
    SearchProgress p;
    p.expanded = stats.expanded;
    p.generated = stats.generated;
    p.best_goal_count = engine.best_goal_count();
    p.elapsed_seconds = seconds;
    p.plans_found = static_cast<int>(engine.improvements().size());
    if (p.plans_found > 0) p.best_plan_length = engine.improvements().back().length;
    return p;
  };
  auto finish = [&](SearchOutcome outcome) -> absl::StatusOr<SearchResult> {
    sample_memory();
    SearchResult result;
    // An anytime engine stopped by a budget still has its best plan.
    const bool has_plan = !engine.improvements().empty();
    if (has_plan &&
        (outcome == SearchOutcome::kTimeLimit || outcome == SearchOutcome::kBudgetExhausted)) {
      outcome = SearchOutcome::kSolved;
    }
    result.outcome = outcome;
    result.stats = stats;
    result.stats.stored_states = std::max(stats.stored_states, engine.StoredStates());
    result.stats.peak_memory_bytes = peak_memory;
    result.stats.search_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    // A cancelled anytime search still hands back its best plan (the outcome says CANCELLED).
    if (outcome == SearchOutcome::kSolved || (outcome == SearchOutcome::kCancelled && has_plan)) {
      result.plan = std::move(engine.plan());
      result.improvements = engine.improvements();
      if (!has_plan) {
        result.improvements.push_back(
            {static_cast<int>(result.plan.size()), stats.expanded, result.stats.search_seconds});
      }
      result.proven_optimal = engine.proven_optimal() || result.plan.empty();
    }
    if (control.on_progress) {
      SearchProgress last = progress(result.stats.search_seconds);
      last.plans_found = static_cast<int>(result.improvements.size());
      if (outcome == SearchOutcome::kSolved)
        last.best_plan_length = static_cast<int>(result.plan.size());
      control.on_progress(last);
    }
    return result;
  };
  // Each better plan of an anytime engine is announced at once, with its actions.
  size_t announced = 0;
  auto announce_plans = [&] {
    if (engine.improvements().size() == announced) return;
    announced = engine.improvements().size();
    if (!control.on_progress) return;
    SearchProgress p = progress(std::chrono::duration<double>(Clock::now() - start).count());
    for (ActionId a : engine.plan()) p.new_plan.push_back(env.task.actions[a]);
    control.on_progress(p);
  };
  // A generator told to stop reports it as a status; that is our outcome, not an error.
  auto stop_status = [&](const absl::Status& status) -> absl::StatusOr<SearchResult> {
    if (absl::IsCancelled(status) && control.cancel != nullptr && control.cancel->cancelled()) {
      return finish(SearchOutcome::kCancelled);
    }
    if (absl::IsDeadlineExceeded(status) && has_deadline && Clock::now() >= deadline_at) {
      return finish(SearchOutcome::kTimeLimit);
    }
    return status;
  };

  if (control.cancel != nullptr && control.cancel->cancelled()) {
    return finish(SearchOutcome::kCancelled);
  }
  if (absl::Status s = engine.Initialize(); !s.ok()) return stop_status(s);
  announce_plans();
  while (!engine.done()) {
    if (control.cancel != nullptr && control.cancel->cancelled()) {
      return finish(SearchOutcome::kCancelled);
    }
    if ((budget.max_expansions > 0 && stats.expanded >= budget.max_expansions) ||
        (budget.max_generated > 0 && stats.generated >= budget.max_generated) ||
        (budget.max_successor_calls > 0 && stats.successor_calls >= budget.max_successor_calls)) {
      return finish(SearchOutcome::kBudgetExhausted);
    }
    if (stats.expanded >= next_clock_at) {
      next_clock_at = stats.expanded + clock_every;
      const Clock::time_point now = Clock::now();
      if (has_deadline && now >= deadline_at) return finish(SearchOutcome::kTimeLimit);
      sample_memory();
      if (budget.max_memory_bytes > 0 && peak_memory > budget.max_memory_bytes) {
        return finish(SearchOutcome::kBudgetExhausted);
      }
      if (control.on_progress && now >= next_progress) {
        next_progress = now + progress_every;
        control.on_progress(progress(std::chrono::duration<double>(now - start).count()));
      }
    }
    if (absl::Status s = engine.Step(); !s.ok()) return stop_status(s);
    announce_plans();
  }
  return finish(engine.outcome());
}

OptionSpec NoveltyMemoryOption() {
  return IntOption("novelty_memory_mb", kDefaultNoveltyMemoryMb, 1, 1 << 20,
                   "memory cap of the novelty tables, in MB");
}

size_t NoveltyBytes(const Options& options) {
  return static_cast<size_t>(options.Int("novelty_memory_mb")) << 20;
}

OptionSpec WithoutDefault(OptionSpec spec) {
  spec.default_text.clear();
  return spec;
}

}  // namespace symbolizer::search
