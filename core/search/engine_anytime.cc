// anytime: a first plan fast, then shorter ones with what is left of the budget, in the manner of
// LAMA's iterated searches. Phase 0 is bfws (width-based, solves large Blocksworld quickly);
// then weighted A* on goal count with weights 5, 3, 2, 1, 1, ... each restarted from scratch
// and bounded by the best plan so far (a child that cannot end a shorter plan is dropped).
// Weighted A* reopens states reached on a shorter path, so a bounded phase that empties its
// open list has seen every state within the bound: no shorter plan exists, and the best one is
// proven optimal. Without a time budget or deadline from the caller, improving stops
// `improve_seconds` after the first plan, so a search without limits still ends.
#include <algorithm>
#include <chrono>
#include <iterator>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/search/best_first.h"
#include "core/util/status_macros.h"

namespace symbolizer::search {
namespace {

constexpr int kWeights[] = {5, 3, 2, 1};

void AddStats(SearchStats& total, const SearchStats& phase) {
  total.expanded += phase.expanded;
  total.generated += phase.generated;
  total.duplicates += phase.duplicates;
  total.pruned_by_novelty += phase.pruned_by_novelty;
  total.successor_calls += phase.successor_calls;
  total.stored_states = std::max(total.stored_states, phase.stored_states);
}

class Anytime : public Engine {
 public:
  Anytime(const EngineEnv& env, int width, size_t novelty_bytes, size_t batch,
          absl::Duration improve_time)
      : Engine(env),
        phase_control_(env.control),
        phase_env_{env.task, env.successors, phase_control_},
        width_(width),
        novelty_bytes_(novelty_bytes),
        batch_(batch),
        improve_time_(improve_time) {
    phase_control_.on_progress = nullptr;  // phases run under this engine's loop
  }

  absl::Status Initialize() override {
    start_ = std::chrono::steady_clock::now();
    return StartPhase();
  }

  absl::Status Step() override {
    if (++steps_ % kClockEvery == 0 && improve_time_ != absl::InfiniteDuration() &&
        !improvements().empty() && std::chrono::steady_clock::now() >= improve_until_) {
      Finish(SearchOutcome::kSolved);
      return absl::OkStatus();
    }
    if (!phase_) return EliminateStep();
    SYM_RETURN_IF_ERROR(phase_->Step());
    stats_ = finished_;
    AddStats(stats_, phase_->stats());
    return phase_->done() ? EndPhase() : absl::OkStatus();
  }

  size_t MemoryBytes() const override { return phase_ ? phase_->MemoryBytes() : 0; }
  int64_t StoredStates() const override { return phase_ ? phase_->StoredStates() : 0; }

 private:
  static constexpr int64_t kClockEvery = 256;
  static constexpr int64_t kEliminationCalls = 200'000;

  // Records plan() as the best plan so far.
  void NoteImprovement() {
    const auto now = std::chrono::steady_clock::now();
    if (improvements().empty() && improve_time_ != absl::InfiniteDuration()) {
      improve_until_ = now + absl::ToChronoNanoseconds(improve_time_);
    }
    mutable_improvements().push_back({static_cast<int>(plan().size()), stats_.expanded,
                                      std::chrono::duration<double>(now - start_).count()});
  }

  // `state` after `action`, or nullopt when it does not apply (one successor call).
  absl::StatusOr<std::optional<State>> Apply(const State& state, ActionId action) {
    const StateView view = state.view();
    SYM_RETURN_IF_ERROR(ExpandBatch(absl::Span<const StateView>(&view, 1)));
    const ExpandResult& r = result();
    for (uint32_t j = r.begin[0]; j < r.begin[1]; ++j) {
      if (r.action[j] != action) continue;
      const uint64_t* bits = r.bits.data() + size_t{j} * words();
      return State(std::vector<uint64_t>(bits, bits + words()),
                   r.snapshots.empty() ? std::string() : r.snapshots[j]);
    }
    return std::nullopt;
  }

  // One successor call of greedy action elimination on plan(): first the plan's states
  // (states_), then for each action i in turn the plan without it, skipping later actions that
  // no longer apply (tail_); a tail that ends in a goal replaces the plan from i on.
  absl::Status EliminateStep() {
    std::vector<ActionId>& p = plan();
    if (++elimination_calls_ > kEliminationCalls) return StartPhase();
    if (states_.size() < p.size() + 1) {  // replaying the plan
      SYM_ASSIGN_OR_RETURN(std::optional<State> next, Apply(states_.back(), p[states_.size() - 1]));
      if (!next) return StartPhase();  // the world does not replay it: leave the plan alone
      states_.push_back(std::move(*next));
      return absl::OkStatus();
    }
    if (next_ < p.size()) {
      SYM_ASSIGN_OR_RETURN(
          std::optional<State> after,
          Apply(tail_states_.empty() ? states_[drop_] : tail_states_.back(), p[next_]));
      if (after) {
        tail_.push_back(p[next_]);
        tail_states_.push_back(std::move(*after));
      }
      ++next_;
      if (next_ < p.size()) return absl::OkStatus();
    }
    // The candidate without action drop_ is complete.
    const State& last = tail_states_.empty() ? states_[drop_] : tail_states_.back();
    if (GoalCount(last.bits.data()) == 0) {
      p.resize(drop_);
      p.insert(p.end(), tail_.begin(), tail_.end());
      states_.resize(drop_ + 1);
      for (State& st : tail_states_) states_.push_back(std::move(st));
      NoteImprovement();
    } else {
      ++drop_;
    }
    return drop_ < p.size() ? BeginCandidate() : StartPhase();
  }

  absl::Status BeginCandidate() {
    tail_.clear();
    tail_states_.clear();
    next_ = drop_ + 1;
    return absl::OkStatus();
  }

  // The next phase: bfws first, then weighted A* on goal count under the best plan's length.
  BestFirstConfig PhaseConfig() {
    BestFirstConfig c;
    if (phase_index_ == 0) {
      c = BfwsConfig(task(), width_, novelty_bytes_, false);
    } else {
      const size_t i = std::min<size_t>(phase_index_ - 1, std::size(kWeights) - 1);
      c = AstarConfig(GoalCountEvaluator(), kWeights[i], false);
      c.bound = static_cast<uint32_t>(plan().size() - 1);
    }
    c.batch = batch_;
    return c;
  }

  absl::Status StartPhase() {
    finished_ = stats_;  // everything so far, elimination included
    // The phase's expansion cap is what is left of ours, so max_expansions stays exact.
    const int64_t max_exp = env_.control.budget.max_expansions;
    if (max_exp > 0)
      phase_control_.budget.max_expansions = std::max<int64_t>(1, max_exp - stats_.expanded);
    phase_ = MakeBestFirst(phase_env_, PhaseConfig());
    SYM_RETURN_IF_ERROR(phase_->Initialize());
    NoteGoalCount(phase_->best_goal_count());
    return phase_->done() ? EndPhase() : absl::OkStatus();
  }

  absl::Status EndPhase() {
    NoteGoalCount(phase_->best_goal_count());
    stats_ = finished_;
    AddStats(stats_, phase_->stats());
    stats_.stored_states = std::max(stats_.stored_states, phase_->StoredStates());
    const SearchOutcome outcome = phase_->outcome();
    if (outcome == SearchOutcome::kSolved) {
      // Phases after the first are bounded, so every plan they find is shorter.
      plan() = std::move(phase_->plan());
      NoteImprovement();
      if (plan().empty() || phase_->proven_optimal()) {
        set_proven_optimal();
        Finish(SearchOutcome::kSolved);
        return absl::OkStatus();
      }
    } else {
      // A complete search ran out of states: after a plan, none shorter exists (the bounded
      // phases reopen states on shorter paths); before one, there is no plan at all.
      if (!improvements().empty()) set_proven_optimal();
      Finish(improvements().empty() ? outcome : SearchOutcome::kSolved);
      return absl::OkStatus();
    }
    phase_.reset();  // free its memory before the next one allocates
    ++phase_index_;
    // One state per call is cheap only where the search itself expands one at a time.
    const size_t batch = batch_ > 0 ? batch_ : env_.successors.preferred_batch();
    if (batch > 1) return StartPhase();
    elimination_calls_ = 0;
    states_.assign(1, task().initial);
    drop_ = 0;
    return BeginCandidate();  // Step runs the elimination while phase_ is empty
  }

  SearchControl phase_control_;
  EngineEnv phase_env_;
  int width_;  // of phase 0's novelty
  size_t novelty_bytes_;
  size_t batch_;
  absl::Duration improve_time_;
  std::unique_ptr<Engine> phase_;
  size_t phase_index_ = 0;
  SearchStats finished_;  // of the phases that ended
  int64_t steps_ = 0;
  std::chrono::steady_clock::time_point start_;
  // Action elimination: the plan's states, the action left out, the next action to try and
  // the candidate's actions and states after the one left out.
  std::vector<State> states_;
  size_t drop_ = 0, next_ = 0;
  std::vector<ActionId> tail_;
  std::vector<State> tail_states_;
  int64_t elimination_calls_ = 0;
  std::chrono::steady_clock::time_point improve_until_ =
      std::chrono::steady_clock::time_point::max();
};

}  // namespace

void RegisterAnytimeEngine(Engines& engines) {
  engines.Add(
      {"anytime",
       "the default: a first plan with bfws, then weighted A* restarts (w = 5, 3, 2, 1) bounded "
       "by the best plan's length until the budget ends or one proves it optimal",
       {IntOption("width", 2, 1, 2, "novelty width of the first phase (bfws)"),
        NoveltyMemoryOption(), BatchOption(),
        IntOption("improve_seconds", 10, 0, 1 << 30,
                  "improving time after the first plan, when the caller sets no time limit")},
       [](const Options& o, const EngineEnv& env) -> absl::StatusOr<std::unique_ptr<Engine>> {
         // Unless set explicitly, the caller's time budget or deadline, when there is one,
         // bounds the improving instead.
         const absl::Duration max_time = env.control.budget.max_time;
         const bool caller_limits_time =
             (max_time > absl::ZeroDuration() && max_time != absl::InfiniteDuration()) ||
             !env.control.deadline.infinite();
         const absl::Duration improve_time = caller_limits_time && !o.Given("improve_seconds")
                                                 ? absl::InfiniteDuration()
                                                 : absl::Seconds(o.Int("improve_seconds"));
         return std::unique_ptr<Engine>(
             std::make_unique<Anytime>(env, static_cast<int>(o.Int("width")), NoveltyBytes(o),
                                       static_cast<size_t>(o.Int("batch")), improve_time));
       }});
}

}  // namespace symbolizer::search
