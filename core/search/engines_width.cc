// The breadth-first family: bfs, iw1, iw2 and siw. States are expanded in the order they were
// stored, so the registry itself is the FIFO queue (no separate open list). IW(k) drops a
// generated state whose novelty rank exceeds k; SIW chains IW searches, each ending at the
// first state with fewer unsatisfied goal literals than its root (IW(1), then IW(2) when IW(1)
// fails), so it needs no domain-specific goal ordering.
#include <algorithm>
#include <memory>
#include <optional>
#include <string>

#include "absl/strings/str_cat.h"
#include "core/search/engine.h"
#include "core/search/novelty.h"
#include "core/util/status_macros.h"

namespace symbolizer::search {
namespace {

enum class WidthMode { kBfs, kIw, kSiw };

class BreadthFirst : public Engine {
 public:
  BreadthFirst(const EngineEnv& env, WidthMode mode, int width, size_t novelty_bytes)
      : Engine(env),
        mode_(mode),
        max_width_(width),
        novelty_bytes_(novelty_bytes),
        fresh_(words()) {}

  absl::Status Initialize() override {
    const int h = GoalCount(task().initial.bits.data());
    NoteGoalCount(h);
    if (h == 0) {
      Finish(SearchOutcome::kSolved);
      return absl::OkStatus();
    }
    Restart(task().initial.bits.data(), task().initial.snapshot, h,
            mode_ == WidthMode::kSiw ? 1 : max_width_);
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
      for (uint32_t j = r.begin[i]; j < r.begin[i + 1]; ++j) {
        const uint64_t* child = r.bits.data() + size_t{j} * w;
        const uint64_t hash = HashBits(child, w);
        if (registry_->Find(child, hash, parent) != kNoState) {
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
        const StateId id = registry_->Insert(child, hash, parent);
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
    target_ = mode_ == WidthMode::kSiw ? h : 1;
    registry_ = std::make_unique<StateRegistry>(words(), StateRegistry::StorageFor(words()));
    registry_->Insert(root_bits_.data(), HashBits(root_bits_.data(), words()));
    nodes_.clear();
    nodes_.push_back(Node{});
    snapshots_.clear();
    if (!snapshot.empty()) snapshots_.push_back(snapshot);
    next_ = 0;
    table_.reset();
    if (mode_ != WidthMode::kBfs) {
      table_ = std::make_unique<NoveltyTable>(task().atoms.size(), width, novelty_bytes_);
      table_->Record(root_bits_.data(), nullptr);
    }
  }

  void Reached(StateId id, int h) {
    std::vector<ActionId> sub = ExtractPlan(nodes_, id);
    prefix_.insert(prefix_.end(), sub.begin(), sub.end());
    if (h == 0) {
      plan() = prefix_;
      if (mode_ == WidthMode::kBfs) set_proven_optimal();  // breadth-first: a shortest plan
      Finish(SearchOutcome::kSolved);
      return;
    }
    // SIW: the next subproblem starts where this one ended.
    std::vector<uint64_t> bits(words());
    registry_->Unpack(id, bits.data());
    std::string snapshot = snapshots_.empty() ? std::string() : snapshots_[id];
    Restart(bits.data(), snapshot, h, 1);
  }

  void SubsearchExhausted() {
    switch (mode_) {
      case WidthMode::kBfs:
        Finish(SearchOutcome::kUnsolvable);
        return;
      case WidthMode::kIw:
        Finish(SearchOutcome::kIncomplete);
        return;
      case WidthMode::kSiw:
        if (width_ < max_width_) {
          // IW(1) failed on this subproblem: retry it with the next width.
          std::vector<uint64_t> bits = root_bits_;
          std::string snapshot = root_snapshot_;
          Restart(bits.data(), snapshot, root_h_, width_ + 1);
          return;
        }
        Finish(SearchOutcome::kIncomplete);
        return;
    }
  }

  WidthMode mode_;
  int max_width_;
  size_t novelty_bytes_;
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

absl::StatusOr<std::unique_ptr<Engine>> MakeWidthEngine(const std::string& name,
                                                        const EngineOptions& options,
                                                        const EngineEnv& env) {
  OptionReader opts(options, name);
  WidthMode mode;
  int width = 0;
  if (name == "bfs") {
    mode = WidthMode::kBfs;
  } else if (name == "iw1" || name == "iw2") {
    mode = WidthMode::kIw;
    width = name == "iw1" ? 1 : 2;
  } else if (name == "siw") {
    mode = WidthMode::kSiw;
    SYM_ASSIGN_OR_RETURN(int64_t w, opts.Int("max_width", 2, 1, 2));
    width = static_cast<int>(w);
  } else {
    return absl::InvalidArgumentError(absl::StrCat("not a breadth-first engine: ", name));
  }
  size_t novelty_bytes = 0;
  if (mode != WidthMode::kBfs) {
    SYM_ASSIGN_OR_RETURN(int64_t mb,
                         opts.Int("novelty_memory_mb", kDefaultNoveltyMemoryMb, 1, 1 << 20));
    novelty_bytes = static_cast<size_t>(mb) << 20;
  }
  SYM_RETURN_IF_ERROR(opts.CheckAllUsed());
  return std::unique_ptr<Engine>(std::make_unique<BreadthFirst>(env, mode, width, novelty_bytes));
}

}  // namespace symbolizer::search
