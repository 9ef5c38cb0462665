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
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/search/engine.h"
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
  Anytime(const EngineEnv& env, EngineOptions first_options, size_t batch,
          absl::Duration improve_time)
      : Engine(env),
        phase_control_(env.control),
        phase_env_{env.task, env.successors, phase_control_},
        first_options_(std::move(first_options)),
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
    SYM_RETURN_IF_ERROR(phase_->Step());
    stats_ = finished_;
    AddStats(stats_, phase_->stats());
    return phase_->done() ? EndPhase() : absl::OkStatus();
  }

  size_t MemoryBytes() const override { return phase_ ? phase_->MemoryBytes() : 0; }
  int64_t StoredStates() const override { return phase_ ? phase_->StoredStates() : 0; }

 private:
  static constexpr int64_t kClockEvery = 256;

  // The next phase's options: bfws first, then weighted A* under the best plan's length.
  EngineOptions PhaseOptions(std::string& name) {
    EngineOptions options;
    if (phase_index_ == 0) {
      name = "bfws";
      options = first_options_;
    } else {
      name = "astar";
      const size_t i = std::min<size_t>(phase_index_ - 1, std::size(kWeights) - 1);
      options["weight"] = absl::StrCat(kWeights[i]);
      options["bound"] = absl::StrCat(plan().size() - 1);
    }
    if (batch_ > 0) options["batch"] = absl::StrCat(batch_);
    return options;
  }

  absl::Status StartPhase() {
    // The phase's expansion cap is what is left of ours, so max_expansions stays exact.
    const int64_t max_exp = env_.control.budget.max_expansions;
    if (max_exp > 0) phase_control_.budget.max_expansions = std::max<int64_t>(1, max_exp - stats_.expanded);
    std::string name;
    const EngineOptions options = PhaseOptions(name);
    SYM_ASSIGN_OR_RETURN(phase_, MakeBestFirstEngine(name, options, phase_env_));
    SYM_RETURN_IF_ERROR(phase_->Initialize());
    NoteGoalCount(phase_->best_goal_count());
    return phase_->done() ? EndPhase() : absl::OkStatus();
  }

  absl::Status EndPhase() {
    NoteGoalCount(phase_->best_goal_count());
    AddStats(finished_, phase_->stats());
    finished_.stored_states = std::max(finished_.stored_states, phase_->StoredStates());
    stats_ = finished_;
    const SearchOutcome outcome = phase_->outcome();
    if (outcome == SearchOutcome::kSolved) {
      // Phases after the first are bounded, so every plan they find is shorter.
      plan() = std::move(phase_->plan());
      const auto now = std::chrono::steady_clock::now();
      if (improvements().empty()) improve_until_ = now + absl::ToChronoNanoseconds(improve_time_);
      mutable_improvements().push_back(
          {static_cast<int>(plan().size()), stats_.expanded,
           std::chrono::duration<double>(now - start_).count()});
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
    return StartPhase();
  }

  SearchControl phase_control_;
  EngineEnv phase_env_;
  EngineOptions first_options_;
  size_t batch_;
  absl::Duration improve_time_;
  std::unique_ptr<Engine> phase_;
  size_t phase_index_ = 0;
  SearchStats finished_;  // of the phases that ended
  int64_t steps_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point improve_until_ = std::chrono::steady_clock::time_point::max();
};

}  // namespace

absl::StatusOr<std::unique_ptr<Engine>> MakeAnytimeEngine(const std::string& name,
                                                          const EngineOptions& options,
                                                          const EngineEnv& env) {
  OptionReader opts(options, name);
  EngineOptions first;
  SYM_ASSIGN_OR_RETURN(int64_t width, opts.Int("width", 2, 1, 2));
  SYM_ASSIGN_OR_RETURN(int64_t mb,
                       opts.Int("novelty_memory_mb", kDefaultNoveltyMemoryMb, 1, 1 << 20));
  first["width"] = absl::StrCat(width);
  first["novelty_memory_mb"] = absl::StrCat(mb);
  SYM_ASSIGN_OR_RETURN(int64_t batch, opts.Int("batch", 0, 1, 1 << 20));
  SYM_ASSIGN_OR_RETURN(int64_t improve, opts.Int("improve_seconds", 10, 0, 1 << 30));
  SYM_RETURN_IF_ERROR(opts.CheckAllUsed());
  // Unless set explicitly, the caller's time budget or deadline, when there is one, bounds the
  // improving instead.
  const absl::Duration max_time = env.control.budget.max_time;
  const bool caller_limits_time =
      (max_time > absl::ZeroDuration() && max_time != absl::InfiniteDuration()) ||
      !env.control.deadline.infinite();
  const absl::Duration improve_time = caller_limits_time && !options.contains("improve_seconds")
                                          ? absl::InfiniteDuration()
                                          : absl::Seconds(improve);
  return std::unique_ptr<Engine>(std::make_unique<Anytime>(env, std::move(first),
                                                           static_cast<size_t>(batch),
                                                           improve_time));
}

}  // namespace symbolizer::search
