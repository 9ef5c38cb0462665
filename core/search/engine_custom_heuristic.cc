// gbfs-custom: greedy best-first search ordered by a caller-supplied StateEvaluator
// (SearchControl::evaluator), ties by goal count, then first in, first out. The goal is tested
// at generation, so a goal state is never sent to the evaluator, and the new children of one
// expansion batch go to the evaluator in one Evaluate call (an expensive evaluator, such as a
// VLM, sees as few and as large batches as the search allows). No reopening: it is greedy.
// Without an evaluator the estimate is the goal count (so generic callers can run it too).
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/search/engine.h"
#include "core/search/open_list.h"
#include "core/util/status_macros.h"

namespace symbolizer::search {
namespace {

class CustomHeuristicBestFirst : public Engine {
 public:
  CustomHeuristicBestFirst(const EngineEnv& env, StateEvaluator* evaluator)
      : Engine(env), evaluator_(evaluator), registry_(words()) {}

  absl::Status Initialize() override {
    const State& init = task().initial;
    const uint64_t* bits = init.bits.data();
    registry_.Insert(bits, HashBits(bits, words()));
    Node root;
    root.h = static_cast<uint32_t>(GoalCount(bits));
    nodes_.push_back(root);
    NoteGoalCount(root.h);
    if (!init.snapshot.empty()) snapshots_.push_back(init.snapshot);
    if (root.h == 0) {
      Finish(SearchOutcome::kSolved);
      return absl::OkStatus();
    }
    // The root is expanded first whatever its estimate, so it is not evaluated.
    open_.Push(0, {0, 0});
    return absl::OkStatus();
  }

  absl::Status Step() override {
    const size_t batch = MaxBatch();
    batch_.clear();
    BucketOpenList::Entry e;
    while (batch_.size() < batch && open_.Pop(e)) {
      Node& n = nodes_[e.id];
      if (n.closed) continue;
      n.closed = 1;
      batch_.push_back(e.id);
    }
    if (batch_.empty()) {
      Finish(SearchOutcome::kUnsolvable);
      return absl::OkStatus();
    }
    views_.clear();
    for (const StateId id : batch_) views_.push_back(View(id));
    SYM_RETURN_IF_ERROR(ExpandBatch(views_));
    const ExpandResult& r = result();
    const size_t w = words();
    fresh_.clear();
    for (size_t i = 0; i < batch_.size(); ++i) {
      const StateId parent = batch_[i];
      for (uint32_t j = r.begin[i]; j < r.begin[i + 1]; ++j) {
        const uint64_t* child = r.bits.data() + size_t{j} * w;
        const uint64_t hash = HashBits(child, w);
        if (registry_.Find(child, hash) != kNoState) {
          ++stats_.duplicates;
          continue;
        }
        Node n;
        n.parent = parent;
        n.action = r.action[j];
        n.g = nodes_[parent].g + 1;
        n.h = static_cast<uint32_t>(GoalCount(child));
        NoteGoalCount(n.h);
        const StateId id = registry_.Insert(child, hash);
        nodes_.push_back(n);
        if (!r.snapshots.empty() || !snapshots_.empty()) {
          snapshots_.resize(id);
          snapshots_.push_back(r.snapshots.empty() ? std::string() : r.snapshots[j]);
        }
        if (n.h == 0) {
          plan() = ExtractPlan(nodes_, id);
          Finish(SearchOutcome::kSolved);
          return absl::OkStatus();
        }
        fresh_.push_back(id);
      }
    }
    if (fresh_.empty()) return absl::OkStatus();
    if (evaluator_ == nullptr) {
      for (const StateId id : fresh_) open_.Push(PackKey(nodes_[id].h), {id, nodes_[id].g});
      return absl::OkStatus();
    }
    views_.clear();
    for (const StateId id : fresh_) views_.push_back(View(id));
    values_.clear();
    SYM_RETURN_IF_ERROR(evaluator_->Evaluate(task(), views_, values_));
    if (values_.size() != fresh_.size()) {
      return absl::InternalError(absl::StrCat("state evaluator returned ", values_.size(),
                                              " values for ", fresh_.size(), " states"));
    }
    for (size_t k = 0; k < fresh_.size(); ++k) {
      if (values_[k] < 0) {
        return absl::InternalError(
            absl::StrCat("state evaluator returned a negative estimate (", values_[k], ")"));
      }
      const Node& n = nodes_[fresh_[k]];
      open_.Push(PackKey(static_cast<uint64_t>(values_[k]), n.h), {fresh_[k], n.g});
    }
    return absl::OkStatus();
  }

  size_t MemoryBytes() const override {
    size_t bytes = registry_.MemoryBytes() + nodes_.MemoryBytes() + open_.MemoryBytes();
    for (const std::string& s : snapshots_) bytes += s.capacity() + sizeof(std::string);
    const ExpandResult& r = result();
    bytes += r.bits.capacity() * sizeof(uint64_t) + r.action.capacity() * sizeof(ActionId) +
             r.begin.capacity() * sizeof(uint32_t);
    return bytes;
  }
  int64_t StoredStates() const override { return static_cast<int64_t>(registry_.size()); }

 private:
  StateView View(StateId id) const {
    return StateView{registry_.span(id), snapshots_.empty() ? absl::string_view()
                                                            : absl::string_view(snapshots_[id])};
  }

  StateEvaluator* evaluator_;  // null: goal count
  StateRegistry registry_;
  ChunkedVector<Node> nodes_;
  std::vector<std::string> snapshots_;  // per state; empty when the world has none
  BucketOpenList open_;
  std::vector<StateId> batch_;
  std::vector<StateId> fresh_;  // new children of this step, to evaluate
  std::vector<StateView> views_;
  std::vector<int64_t> values_;
};

}  // namespace

absl::StatusOr<std::unique_ptr<Engine>> MakeCustomHeuristicEngine(const std::string& name,
                                                                  const EngineOptions& options,
                                                                  const EngineEnv& env) {
  OptionReader opts(options, name);
  SYM_RETURN_IF_ERROR(opts.CheckAllUsed());
  return std::unique_ptr<Engine>(
      std::make_unique<CustomHeuristicBestFirst>(env, env.control.evaluator));
}

}  // namespace symbolizer::search
