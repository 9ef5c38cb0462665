// The best-first engine: pops up to a batch of the best open states, expands them in one call,
// evaluates each new child with the key's evaluators as it is generated (batched evaluators,
// such as a caller's model, once per step over all of the step's new children) and pushes it.
#include "core/search/best_first.h"

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/search/open_list.h"
#include "core/util/status_macros.h"

namespace symbolizer::search {
namespace {

class BestFirst : public Engine {
 public:
  BestFirst(const EngineEnv& env, BestFirstConfig config)
      : Engine(env),
        c_(std::move(config)),
        registry_(StateRegistry::ForTask(task())),
        open_(/*keep_g=*/(c_.reopen || c_.bound != kNoBound) && !c_.reopened_key_is_lower) {
    if (c_.bound != kNoBound) c_.reopen = true;
    for (const EvaluatorPtr& e : c_.key) {
      if (e->observes_expansions()) observers_.push_back(e.get());
      batched_ = batched_ || e->batched();
    }
    set_batch(c_.batch);
  }

  absl::Status Initialize() override {
    const State& init = task().initial;
    const uint64_t* bits = init.bits.data();
    registry_.Insert(bits);
    Node root;
    root.h = static_cast<uint32_t>(GoalCount(bits));
    nodes_.push_back(root);
    NoteGoalCount(root.h);
    if (!init.snapshot.empty()) snapshots_.push_back(init.snapshot);
    // Evaluated (the novelty tables see it) even when it is a goal; batched evaluators skip
    // it, as it is expanded first whatever its estimate.
    const uint64_t key = Key(EvalState{0, bits, 0, root.h, nullptr}, false).first;
    if (c_.goal_at_generation && root.h == 0) {
      Finish(SearchOutcome::kSolved);
      return absl::OkStatus();
    }
    open_.Push(key, {0, 0});
    return absl::OkStatus();
  }

  absl::Status Step() override {
    // Pop up to a batch of live entries.
    const size_t batch = MaxBatch();
    batch_.clear();
    BucketOpenList::Entry e;
    while (batch_.size() < batch && open_.Pop(e)) {
      Node& n = nodes_[e.id];
      // Expanded already, or stale after a reopening.
      if (n.closed || (open_.keeps_g() && e.g != n.g)) continue;
      if (!c_.goal_at_generation && n.h == 0) {
        plan() = ExtractPlan(nodes_, e.id);
        if (c_.first_goal_optimal) set_proven_optimal();
        Finish(SearchOutcome::kSolved);
        return absl::OkStatus();
      }
      n.closed = 1;
      batch_.push_back(e.id);
    }
    if (batch_.empty()) {
      Finish(SearchOutcome::kUnsolvable);
      return absl::OkStatus();
    }
    // The batch's states, unpacked once (sized first: the views point into the buffer).
    const size_t w = words();
    batch_bits_.resize(batch_.size() * w);
    views_.clear();
    for (size_t i = 0; i < batch_.size(); ++i) {
      const StateId id = batch_[i];
      uint64_t* bits = batch_bits_.data() + i * w;
      registry_.Unpack(id, bits);
      for (Evaluator* o : observers_) o->Expanded(bits, nodes_[id].parent, registry_);
      views_.push_back(StateView{absl::Span<const uint64_t>(bits, w), Snapshot(id)});
    }
    SYM_RETURN_IF_ERROR(ExpandBatch(views_));
    const ExpandResult& r = result();
    for (size_t i = 0; i < batch_.size(); ++i) {
      const Node& p = nodes_[batch_[i]];
      const EvalState parent{batch_[i], batch_bits_.data() + i * w, p.g, p.h, nullptr};
      // The children's table slots first, so that their cache misses overlap (6-9 % faster on
      // Blocks 10-40 and Hanoi 11-12).
      registry_.Prefetch(r.bits.data() + size_t{r.begin[i]} * w, r.begin[i + 1] - r.begin[i],
                         parent.id);
      for (uint32_t j = r.begin[i]; j < r.begin[i + 1]; ++j) {
        if (Generate(parent, r, j, r.begin[i])) return absl::OkStatus();
      }
    }
    return batched_ ? PushPending() : absl::OkStatus();
  }

  size_t MemoryBytes() const override {
    size_t bytes = registry_.MemoryBytes() + nodes_.MemoryBytes() + open_.MemoryBytes();
    for (const EvaluatorPtr& e : c_.key) bytes += e->MemoryBytes();
    for (const std::string& s : snapshots_) bytes += s.capacity() + sizeof(std::string);
    const ExpandResult& r = result();
    bytes += r.bits.capacity() * sizeof(uint64_t) + r.action.capacity() * sizeof(ActionId) +
             r.begin.capacity() * sizeof(uint32_t);
    return bytes;
  }
  int64_t StoredStates() const override { return static_cast<int64_t>(registry_.size()); }

 private:
  using Values = std::array<uint64_t, 3>;

  // The key of `s` and the values it packs (batched evaluators' slots are 0 until PushPending).
  std::pair<uint64_t, Values> Key(const EvalState& s, bool reopened) {
    Values v = {0, 0, 0};
    for (size_t k = 0; k < c_.key.size(); ++k) {
      v[k] = reopened ? c_.key[k]->Reevaluate(s) : c_.key[k]->Evaluate(s);
    }
    return {PackKey(v[0], v[1], v[2]), v};
  }

  void Push(const EvalState& s, bool reopened) {
    const auto [key, values] = Key(s, reopened);
    if (batched_) {
      pending_.push_back({s.id, s.g, values});
    } else {
      open_.Push(key, {s.id, s.g});
    }
  }

  // The step's new states through the batched evaluators, then onto the open list.
  absl::Status PushPending() {
    if (pending_.empty()) return absl::OkStatus();
    const size_t w = words();
    pending_bits_.resize(pending_.size() * w);
    views_.clear();
    for (size_t i = 0; i < pending_.size(); ++i) {
      uint64_t* bits = pending_bits_.data() + i * w;
      registry_.Unpack(pending_[i].id, bits);
      views_.push_back(StateView{absl::Span<const uint64_t>(bits, w), Snapshot(pending_[i].id)});
    }
    for (size_t k = 0; k < c_.key.size(); ++k) {
      if (!c_.key[k]->batched()) continue;
      SYM_RETURN_IF_ERROR(c_.key[k]->EvaluateBatch(task(), views_, batch_values_));
      for (size_t i = 0; i < pending_.size(); ++i) pending_[i].values[k] = batch_values_[i];
    }
    for (const Pending& p : pending_) {
      open_.Push(PackKey(p.values[0], p.values[1], p.values[2]), {p.id, p.g});
    }
    pending_.clear();
    return absl::OkStatus();
  }

  absl::string_view Snapshot(StateId id) const {
    return snapshots_.empty() ? absl::string_view() : absl::string_view(snapshots_[id]);
  }

  // Handles successor j of `parent`, whose successors (prefetched) begin at `first`; true when
  // it ends the search (a goal).
  bool Generate(const EvalState& parent, const ExpandResult& r, uint32_t j, uint32_t first) {
    const size_t w = words();
    const uint64_t* child = r.bits.data() + size_t{j} * w;
    const uint32_t g = parent.g + 1;
    if (g >= c_.bound && (g > c_.bound || GoalCount(child) != 0)) return false;
    StateId id = registry_.FindPrefetched(j - first);
    if (id != kNoState) {
      Node& n = nodes_[id];
      if (c_.reopen && g < n.g) {
        n.parent = parent.id;
        n.action = r.action[j];
        n.g = g;
        n.closed = 0;
        Push(EvalState{id, child, g, n.h, &parent}, true);
      } else {
        ++stats_.duplicates;
      }
      return false;
    }
    Node n;
    n.parent = parent.id;
    n.action = r.action[j];
    n.g = g;
    n.h = static_cast<uint32_t>(GoalCount(child));
    NoteGoalCount(n.h);
    const EvalState s{static_cast<StateId>(nodes_.size()), child, g, n.h, &parent};
    id = registry_.InsertMissed();
    nodes_.push_back(n);
    if (!r.snapshots.empty() || !snapshots_.empty()) {
      snapshots_.resize(id);
      snapshots_.push_back(r.snapshots.empty() ? std::string() : r.snapshots[j]);
    }
    if (c_.goal_at_generation && n.h == 0) {
      plan() = ExtractPlan(nodes_, id);
      Finish(SearchOutcome::kSolved);
      return true;
    }
    Push(s, false);
    return false;
  }

  struct Pending {
    StateId id;
    uint32_t g;
    Values values;
  };

  BestFirstConfig c_;
  std::vector<Evaluator*> observers_;  // evaluators that see every expanded state
  bool batched_ = false;               // some evaluator is batched: push after the step
  StateRegistry registry_;
  ChunkedVector<Node> nodes_;
  std::vector<std::string> snapshots_;  // per state; empty when the world has none
  BucketOpenList open_;
  std::vector<StateId> batch_;
  std::vector<StateView> views_;
  std::vector<uint64_t> batch_bits_;  // the batch's states, unpacked
  std::vector<Pending> pending_;      // batched: the step's new states, not yet pushed
  std::vector<uint64_t> pending_bits_;
  std::vector<uint64_t> batch_values_;
};

}  // namespace

OptionSpec BoundOption() {
  return WithoutDefault(
      IntOption("bound", 0, 0, kNoBound - 1, "only plans of at most this length"));
}

OptionSpec BatchOption() {
  return WithoutDefault(
      IntOption("batch", 0, 1, 1 << 20, "states per Expand call (default: the generator's)"));
}

std::unique_ptr<Engine> MakeBestFirst(const EngineEnv& env, BestFirstConfig config) {
  return std::make_unique<BestFirst>(env, std::move(config));
}

}  // namespace symbolizer::search
