// The breadth-first family: bfs, iw1, iw2 and siw, one engine configured by its novelty
// widths. States are expanded in the order they were stored, so the registry itself is the
// FIFO queue (no separate open list). IW(k) drops a generated state whose novelty rank exceeds
// k; SIW chains IW searches, each ending at the first state with fewer unsatisfied goal
// literals than its root (IW(1), then IW(2) when IW(1) fails), so it needs no domain-specific
// goal ordering.
#include <algorithm>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/search/engine.h"
#include "core/search/novelty.h"
#include "core/util/status_macros.h"

namespace symbolizer::search {
namespace {

struct WidthConfig {
  // Novelty widths tried on each (sub)problem, from first_width up to max_width; 0: no
  // pruning (bfs: complete, its plans shortest).
  int first_width = 0;
  int max_width = 0;
  // SIW: each subsearch ends at the first state with fewer unsatisfied goals than its root.
  bool serialized = false;
  size_t novelty_bytes = 0;
};

class BreadthFirst : public Engine {
 public:
  BreadthFirst(const EngineEnv& env, const WidthConfig& config)
      : Engine(env), c_(config), fresh_(words()) {}

  absl::Status Initialize() override {
    const int h = GoalCount(task().initial.bits.data());
    NoteGoalCount(h);
    if (h == 0) {
      Finish(SearchOutcome::kSolved);
      return absl::OkStatus();
    }
    Restart(task().initial.bits.data(), task().initial.snapshot, h, c_.first_width);
    return absl::OkStatus();
  }

  absl::Status Step() override {
    const size_t w = words();
    const size_t available = registry_->size() - next_;
    if (available == 0) {
      SubsearchExhausted();
      return absl::OkStatus();
    }
    const size_t batch = std::min(available, MaxBatch());
    // The batch's states, unpacked once (sized first: the views point into the buffer).
    batch_bits_.resize(batch * w);
    views_.clear();
    for (size_t i = 0; i < batch; ++i) {
      uint64_t* bits = batch_bits_.data() + i * w;
      registry_->Unpack(static_cast<StateId>(next_ + i), bits);
      views_.push_back(StateView{
          absl::Span<const uint64_t>(bits, w),
          snapshots_.empty() ? absl::string_view() : absl::string_view(snapshots_[next_ + i])});
    }
    const StateId first = static_cast<StateId>(next_);
    next_ += batch;
    SYM_RETURN_IF_ERROR(ExpandBatch(views_));
    const ExpandResult& r = result();
    for (size_t i = 0; i < batch; ++i) {
      const StateId parent = first + static_cast<StateId>(i);
      const uint64_t* pbits = batch_bits_.data() + i * w;
      registry_->Prefetch(r.bits.data() + size_t{r.begin[i]} * w, r.begin[i + 1] - r.begin[i],
                          parent);
      for (uint32_t j = r.begin[i]; j < r.begin[i + 1]; ++j) {
        const uint64_t* child = r.bits.data() + size_t{j} * w;
        if (registry_->FindPrefetched(j - r.begin[i]) != kNoState) {
          ++stats_.duplicates;
          continue;
        }
        const int h = GoalCount(child);
        NoteGoalCount(h);
        const bool reached = h < target_;  // target_ is 1 (the goal) except in SIW
        if (!reached && table_ != nullptr) {
          FreshBits(child, pbits, w, fresh_.data());
          if (table_->EvaluateAndRecord(child, fresh_.data()) > width_) {
            ++stats_.pruned_by_novelty;
            continue;
          }
        }
        const StateId id = registry_->InsertMissed();
        nodes_.push_back(Node{parent, r.action[j], nodes_[parent].g + 1});
        if (!r.snapshots.empty() || !snapshots_.empty()) {
          snapshots_.resize(id);
          snapshots_.push_back(r.snapshots.empty() ? std::string() : r.snapshots[j]);
        }
        if (reached) {
          Reached(id, h);
          return absl::OkStatus();
        }
      }
    }
    return absl::OkStatus();
  }

  size_t MemoryBytes() const override {
    size_t bytes = (registry_ != nullptr ? registry_->MemoryBytes() : 0) + nodes_.MemoryBytes() +
                   (table_ != nullptr ? table_->MemoryBytes() : 0);
    for (const std::string& s : snapshots_) bytes += s.capacity() + sizeof(std::string);
    const ExpandResult& r = result();
    bytes += r.bits.capacity() * sizeof(uint64_t) + r.action.capacity() * sizeof(ActionId) +
             r.begin.capacity() * sizeof(uint32_t);
    return bytes + prefix_.capacity() * sizeof(ActionId);
  }
  int64_t StoredStates() const override {
    return std::max<int64_t>(peak_stored_, registry_ ? static_cast<int64_t>(registry_->size()) : 0);
  }

 private:
  // Starts a (sub)search from `bits` with IW width `width` (ignored by bfs).
  void Restart(const uint64_t* bits, const std::string& snapshot, int h, int width) {
    if (registry_ != nullptr) {
      peak_stored_ = std::max<int64_t>(peak_stored_, static_cast<int64_t>(registry_->size()));
    }
    root_bits_.assign(bits, bits + words());
    root_snapshot_ = snapshot;
    root_h_ = h;
    width_ = width;
    target_ = c_.serialized ? h : 1;
    registry_ = std::make_unique<StateRegistry>(StateRegistry::ForTask(task()));
    registry_->Insert(root_bits_.data());
    nodes_.clear();
    nodes_.push_back(Node{});
    snapshots_.clear();
    if (!snapshot.empty()) snapshots_.push_back(snapshot);
    next_ = 0;
    table_.reset();
    if (width > 0) {
      table_ = std::make_unique<NoveltyTable>(task().atoms.size(), width, c_.novelty_bytes);
      table_->Record(root_bits_.data(), nullptr);
    }
  }

  void Reached(StateId id, int h) {
    std::vector<ActionId> sub = ExtractPlan(nodes_, id);
    prefix_.insert(prefix_.end(), sub.begin(), sub.end());
    if (h == 0) {
      plan() = prefix_;
      if (c_.max_width == 0) set_proven_optimal();  // breadth-first: a shortest plan
      Finish(SearchOutcome::kSolved);
      return;
    }
    // SIW: the next subproblem starts where this one ended.
    std::vector<uint64_t> bits(words());
    registry_->Unpack(id, bits.data());
    std::string snapshot = snapshots_.empty() ? std::string() : snapshots_[id];
    Restart(bits.data(), snapshot, h, c_.first_width);
  }

  void SubsearchExhausted() {
    if (width_ < c_.max_width) {
      // IW(1) failed on this subproblem: retry it with the next width.
      std::vector<uint64_t> bits = root_bits_;
      std::string snapshot = root_snapshot_;
      Restart(bits.data(), snapshot, root_h_, width_ + 1);
      return;
    }
    // bfs saw every reachable state; a pruning search may have missed the goal.
    Finish(c_.max_width == 0 ? SearchOutcome::kUnsolvable : SearchOutcome::kIncomplete);
  }

  WidthConfig c_;
  int width_ = 0;
  int target_ = 1;
  int root_h_ = 0;
  std::vector<uint64_t> root_bits_;
  std::string root_snapshot_;
  std::unique_ptr<StateRegistry> registry_;
  ChunkedVector<Node> nodes_;
  std::vector<std::string> snapshots_;
  std::unique_ptr<NoveltyTable> table_;
  size_t next_ = 0;
  int64_t peak_stored_ = 0;
  std::vector<ActionId> prefix_;  // SIW: the plan of the subproblems solved so far
  std::vector<StateView> views_;
  std::vector<uint64_t> batch_bits_;  // the batch's states, unpacked
  std::vector<uint64_t> fresh_;
};

}  // namespace

void RegisterWidthEngines(Engines& engines) {
  using Made = absl::StatusOr<std::unique_ptr<Engine>>;
  auto add = [&engines](std::string name, std::string doc, OptionSchema options,
                        std::function<WidthConfig(const Options&)> config) {
    engines.Add({std::move(name), std::move(doc), std::move(options),
                 [config](const Options& o, const EngineEnv& env) -> Made {
                   return std::unique_ptr<Engine>(std::make_unique<BreadthFirst>(env, config(o)));
                 }});
  };
  add("bfs", "breadth-first search; optimal in plan length", {},
      [](const Options&) { return WidthConfig{}; });
  for (int k : {1, 2}) {
    add(absl::StrCat("iw", k),
        absl::StrCat("iterated width ", k, ": breadth-first, pruning states with no new atom",
                     k == 2 ? " pair" : "", " (incomplete)"),
        {NoveltyMemoryOption()}, [k](const Options& o) {
          return WidthConfig{k, k, false, NoveltyBytes(o)};
        });
  }
  add("siw",
      "serialized IW: IW(1), then IW(2), to each state with fewer unsatisfied goals "
      "(domain-independent)",
      {IntOption("max_width", 2, 1, 2, "the widest IW tried on a subproblem"),
       NoveltyMemoryOption()},
      [](const Options& o) {
        return WidthConfig{1, static_cast<int>(o.Int("max_width")), true, NoveltyBytes(o)};
      });
}

}  // namespace symbolizer::search
