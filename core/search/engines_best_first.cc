// The best-first family: gbfs, astar, symbolizer, gbfs-novelty, bfws. One engine, five
// priority functions; they differ in the key, where the goal is tested, whether closed nodes
// are reopened on a cheaper path, and which novelty table (if any) ranks a state.
#include <algorithm>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "core/search/engine.h"
#include "core/search/novelty.h"
#include "core/search/open_list.h"
#include "core/util/status_macros.h"

namespace symbolizer::search {
namespace {

enum class Mode { kGbfs, kAstar, kSymbolizer, kGbfsNovelty, kBfws };

constexpr uint32_t kNoBound = 0xffffffffu;

struct Params {
  Mode mode = Mode::kGbfs;
  bool blind = false;         // astar: h = 0
  int width = 2;              // novelty width for symbolizer / gbfs-novelty / bfws
  bool high_g_first = false;  // symbolizer: among equal f, prefer larger g
  int weight = 1;             // symbolizer, astar: f = g + weight * goal count
  size_t novelty_bytes = 0;
  // Only plans of at most `bound` steps: a child deeper than that, or at that depth and not a
  // goal, is dropped (the anytime engine's restarts prune by the best plan's length).
  uint32_t bound = kNoBound;
  size_t batch = 0;  // states per Expand call; 0: the generator's preference
};

constexpr uint32_t kMaxKeyPart = (1u << 21) - 1;

class BestFirst : public Engine {
 public:
  BestFirst(const EngineEnv& env, const Params& p)
      : Engine(env),
        p_(p),
        registry_(words(), StateRegistry::StorageFor(words())),
        fresh_(words()),
        parent_of_expanded_(words()),
        novelty_(task().atoms.size(), p.width, p.novelty_bytes),
        partitioned_(task().atoms.size(), p.width, static_cast<size_t>(num_goals()) + 1,
                     p.novelty_bytes) {
    // Under a bound every engine reopens states reached on a shorter path: otherwise a state
    // first reached too deep would hide the plans through it, and "no plan within the bound"
    // would not mean none exists.
    reopen_ = p.mode == Mode::kAstar || p.mode == Mode::kSymbolizer || p.bound != kNoBound;
    goal_at_generation_ = p.mode == Mode::kGbfsNovelty || p.mode == Mode::kBfws;
    set_batch(p.batch);
  }

  absl::Status Initialize() override {
    const State& init = task().initial;
    const uint64_t* bits = init.bits.data();
    registry_.Insert(bits, HashBits(bits, words()));
    Node root;
    root.h = static_cast<uint32_t>(GoalCount(bits));
    root.rank = 1;
    nodes_.push_back(root);
    NoteGoalCount(root.h);
    if (!init.snapshot.empty()) snapshots_.push_back(init.snapshot);
    if (p_.mode == Mode::kGbfsNovelty) novelty_.Record(bits, nullptr);
    if (p_.mode == Mode::kBfws) partitioned_.table(root.h).Record(bits, nullptr);
    if (goal_at_generation_ && root.h == 0) {
      Finish(SearchOutcome::kSolved);
      return absl::OkStatus();
    }
    open_.Push(Key(root), {0, 0});
    return absl::OkStatus();
  }

  absl::Status Step() override {
    // Pop up to a batch of live entries.
    const size_t batch = MaxBatch();
    batch_.clear();
    BucketOpenList::Entry e;
    while (batch_.size() < batch && open_.Pop(e)) {
      Node& n = nodes_[e.id];
      if (n.closed || e.g != n.g) continue;  // stale after a reopening, or expanded already
      if (!goal_at_generation_ && n.h == 0) {
        plan() = ExtractPlan(nodes_, e.id);
        // Blind A* expands in order of g: the first goal is a shortest plan.
        if (p_.mode == Mode::kAstar && p_.blind) set_proven_optimal();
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
      if (p_.mode == Mode::kSymbolizer) RecordExpanded(id, bits);
      views_.push_back(
          StateView{absl::Span<const uint64_t>(bits, w),
                    snapshots_.empty() ? absl::string_view() : absl::string_view(snapshots_[id])});
    }
    SYM_RETURN_IF_ERROR(ExpandBatch(views_));
    const ExpandResult& r = result();
    for (size_t i = 0; i < batch_.size(); ++i) {
      const StateId parent = batch_[i];
      const uint64_t* pbits = batch_bits_.data() + i * w;
      for (uint32_t j = r.begin[i]; j < r.begin[i + 1]; ++j) {
        if (Generate(parent, pbits, r, j)) return absl::OkStatus();
      }
    }
    return absl::OkStatus();
  }

  size_t MemoryBytes() const override {
    size_t bytes = registry_.MemoryBytes() + nodes_.MemoryBytes() + open_.MemoryBytes() +
                   novelty_.MemoryBytes() + partitioned_.MemoryBytes();
    for (const std::string& s : snapshots_) bytes += s.capacity() + sizeof(std::string);
    const ExpandResult& r = result();
    bytes += r.bits.capacity() * sizeof(uint64_t) + r.action.capacity() * sizeof(ActionId) +
             r.begin.capacity() * sizeof(uint32_t);
    return bytes;
  }
  int64_t StoredStates() const override { return static_cast<int64_t>(registry_.size()); }

 private:
  uint64_t Key(const Node& n) const {
    switch (p_.mode) {
      case Mode::kGbfs:
        return PackKey(n.h);
      case Mode::kAstar: {
        const uint32_t h = p_.blind ? 0 : n.h;
        return PackKey(n.g + static_cast<uint64_t>(p_.weight) * h, h);
      }
      case Mode::kSymbolizer: {
        const uint64_t f = n.g + static_cast<uint64_t>(p_.weight) * n.h;
        const uint32_t g = std::min(n.g, kMaxKeyPart);
        return PackKey(f, p_.high_g_first ? kMaxKeyPart - g : g, n.rank);
      }
      case Mode::kGbfsNovelty:
        return PackKey(n.h, n.rank);
      case Mode::kBfws:
        return PackKey(n.rank, n.h);
    }
    return 0;
  }

  // Symbolizer records a state's tuples when it is expanded (as the reference does). Its
  // parent was expanded, hence recorded, before it, so only tuples with a fresh atom are new.
  void RecordExpanded(StateId id, const uint64_t* bits) {
    const StateId parent = nodes_[id].parent;
    if (parent == kNoState) {
      novelty_.Record(bits, nullptr);
      return;
    }
    registry_.Unpack(parent, parent_of_expanded_.data());
    FreshBits(bits, parent_of_expanded_.data(), words(), fresh_.data());
    novelty_.Record(bits, fresh_.data());
  }

  // Handles successor j of `parent`; true when it ends the search (a goal).
  bool Generate(StateId parent, const uint64_t* pbits, const ExpandResult& r, uint32_t j) {
    const size_t w = words();
    const uint64_t* child = r.bits.data() + size_t{j} * w;
    const uint64_t hash = HashBits(child, w);
    const uint32_t g = nodes_[parent].g + 1;
    if (g >= p_.bound && (g > p_.bound || GoalCount(child) != 0)) return false;
    StateId id = registry_.Find(child, hash, parent);
    if (id != kNoState) {
      Node& n = nodes_[id];
      if (reopen_ && g < n.g) {
        n.parent = parent;
        n.action = r.action[j];
        n.g = g;
        n.closed = 0;
        if (p_.mode == Mode::kSymbolizer) {
          FreshBits(child, pbits, w, fresh_.data());
          n.rank = static_cast<uint32_t>(novelty_.Evaluate(child, fresh_.data()));
        }
        open_.Push(Key(n), {id, g});
      } else {
        ++stats_.duplicates;
      }
      return false;
    }
    Node n;
    n.parent = parent;
    n.action = r.action[j];
    n.g = g;
    n.h = static_cast<uint32_t>(GoalCount(child));
    NoteGoalCount(n.h);
    switch (p_.mode) {
      case Mode::kSymbolizer:
        FreshBits(child, pbits, w, fresh_.data());
        n.rank = static_cast<uint32_t>(novelty_.Evaluate(child, fresh_.data()));
        break;
      case Mode::kGbfsNovelty:
        FreshBits(child, pbits, w, fresh_.data());
        n.rank = static_cast<uint32_t>(novelty_.EvaluateAndRecord(child, fresh_.data()));
        break;
      case Mode::kBfws: {
        // The parent's tuples are in the child's partition only when their goal counts agree.
        const bool same = nodes_[parent].h == n.h;
        if (same) FreshBits(child, pbits, w, fresh_.data());
        n.rank = static_cast<uint32_t>(
            partitioned_.table(n.h).EvaluateAndRecord(child, same ? fresh_.data() : nullptr));
        break;
      }
      default:
        break;
    }
    id = registry_.Insert(child, hash, parent);
    nodes_.push_back(n);
    if (!r.snapshots.empty() || !snapshots_.empty()) {
      snapshots_.resize(id);
      snapshots_.push_back(r.snapshots.empty() ? std::string() : r.snapshots[j]);
    }
    if (goal_at_generation_ && n.h == 0) {
      plan() = ExtractPlan(nodes_, id);
      Finish(SearchOutcome::kSolved);
      return true;
    }
    open_.Push(Key(n), {id, g});
    return false;
  }

  Params p_;
  bool reopen_ = false;
  bool goal_at_generation_ = false;
  StateRegistry registry_;
  ChunkedVector<Node> nodes_;
  std::vector<std::string> snapshots_;  // per state; empty when the world has none
  BucketOpenList open_;
  std::vector<StateId> batch_;
  std::vector<StateView> views_;
  std::vector<uint64_t> batch_bits_;  // the batch's states, unpacked
  std::vector<uint64_t> fresh_;
  std::vector<uint64_t> parent_of_expanded_;  // symbolizer: scratch for RecordExpanded
  NoveltyTable novelty_;                      // symbolizer, gbfs-novelty
  PartitionedNovelty partitioned_;            // bfws: one table per goal count
};

}  // namespace

absl::StatusOr<std::unique_ptr<Engine>> MakeBestFirstEngine(const std::string& name,
                                                            const EngineOptions& options,
                                                            const EngineEnv& env) {
  OptionReader opts(options, name);
  Params p;
  if (name == "gbfs") {
    p.mode = Mode::kGbfs;
  } else if (name == "astar") {
    p.mode = Mode::kAstar;
    absl::StatusOr<std::string> h = opts.Choice("heuristic", "goalcount", {"goalcount", "blind"});
    if (!h.ok()) return h.status();
    p.blind = *h == "blind";
    SYM_ASSIGN_OR_RETURN(int64_t weight, opts.Int("weight", 1, 1, 1000));
    p.weight = static_cast<int>(weight);
  } else if (name == "symbolizer") {
    p.mode = Mode::kSymbolizer;
    absl::StatusOr<std::string> ties = opts.Choice("g_ties", "low", {"low", "high"});
    if (!ties.ok()) return ties.status();
    p.high_g_first = *ties == "high";
    SYM_ASSIGN_OR_RETURN(int64_t weight, opts.Int("weight", 1, 1, 1000));
    p.weight = static_cast<int>(weight);
  } else if (name == "gbfs-novelty") {
    p.mode = Mode::kGbfsNovelty;
  } else if (name == "bfws") {
    p.mode = Mode::kBfws;
  } else {
    return absl::InvalidArgumentError(absl::StrCat("not a best-first engine: ", name));
  }
  if (p.mode == Mode::kSymbolizer || p.mode == Mode::kGbfsNovelty || p.mode == Mode::kBfws) {
    SYM_ASSIGN_OR_RETURN(int64_t width, opts.Int("width", 2, 1, 2));
    p.width = static_cast<int>(width);
    SYM_ASSIGN_OR_RETURN(int64_t mb,
                         opts.Int("novelty_memory_mb", kDefaultNoveltyMemoryMb, 1, 1 << 20));
    p.novelty_bytes = static_cast<size_t>(mb) << 20;
  } else {
    p.width = 1;
    p.novelty_bytes = 0;
  }
  SYM_ASSIGN_OR_RETURN(int64_t bound, opts.Int("bound", kNoBound, 0, kNoBound - 1));
  p.bound = static_cast<uint32_t>(bound);
  SYM_ASSIGN_OR_RETURN(int64_t batch, opts.Int("batch", 0, 1, 1 << 20));
  p.batch = static_cast<size_t>(batch);
  SYM_RETURN_IF_ERROR(opts.CheckAllUsed());
  return std::unique_ptr<Engine>(std::make_unique<BestFirst>(env, p));
}

}  // namespace symbolizer::search
