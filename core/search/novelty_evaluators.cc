// Novelty ranks as evaluators: w.r.t. one table, recorded when states are generated or when
// they are expanded, or w.r.t. one table per value of another evaluator (BFWS). A child's
// tuples without an atom its parent lacks were all in the parent; when the parent was
// recorded in the same table, only the child's fresh atoms are looked at (see novelty.h).
#include <memory>
#include <vector>

#include "core/search/evaluator.h"
#include "core/search/novelty.h"

namespace symbolizer::search {
namespace {

// What both novelty evaluators keep: scratch for a child's fresh atoms, and the ranks of the
// states generated so far (by id) when a reopened state keeps its first rank.
class NoveltyRank : public Evaluator {
 protected:
  NoveltyRank(const NoveltyParams& p, bool remember)
      : remember_(remember), words_((p.num_atoms + 63) / 64), fresh_(words_) {}

  uint64_t Keep(StateId id, int rank) {
    if (remember_) {
      if (ranks_.size() <= id) ranks_.resize(size_t{id} + 1);
      ranks_[id] = static_cast<uint8_t>(rank);
    }
    return static_cast<uint64_t>(rank);
  }
  // child & ~parent; null (every atom) for the root.
  const uint64_t* FreshFromParent(const EvalState& s) {
    if (s.parent == nullptr) return nullptr;
    FreshBits(s.bits, s.parent->bits, words_, fresh_.data());
    return fresh_.data();
  }
  size_t RanksBytes() const { return ranks_.capacity(); }

  const bool remember_;
  std::vector<uint8_t> ranks_;
  const size_t words_;
  std::vector<uint64_t> fresh_;
};

class Novelty : public NoveltyRank {
 public:
  explicit Novelty(const NoveltyParams& p)
      : NoveltyRank(p, p.remember_ranks && p.record == NoveltyRecord::kOnGeneration),
        record_(p.record),
        table_(p.num_atoms, p.width, p.memory_bytes),
        parent_bits_(words_) {}

  uint64_t Evaluate(const EvalState& s) override {
    const uint64_t* fresh = FreshFromParent(s);
    if (record_ == NoveltyRecord::kOnExpansion) return table_.Evaluate(s.bits, fresh);
    return Keep(s.id, table_.EvaluateAndRecord(s.bits, fresh));
  }
  uint64_t Reevaluate(const EvalState& s) override {
    if (remember_) return ranks_[s.id];
    return table_.Evaluate(s.bits, FreshFromParent(s));
  }
  bool observes_expansions() const override { return record_ == NoveltyRecord::kOnExpansion; }
  // An expanded state's parent was expanded, hence recorded, before it.
  void Expanded(const uint64_t* bits, StateId parent, const StateRegistry& states) override {
    if (parent == kNoState) {
      table_.Record(bits, nullptr);
      return;
    }
    states.Unpack(parent, parent_bits_.data());
    FreshBits(bits, parent_bits_.data(), words_, fresh_.data());
    table_.Record(bits, fresh_.data());
  }
  size_t MemoryBytes() const override { return table_.MemoryBytes() + RanksBytes(); }

 private:
  NoveltyRecord record_;
  NoveltyTable table_;
  std::vector<uint64_t> parent_bits_;
};

class PartitionedNoveltyRank : public NoveltyRank {
 public:
  PartitionedNoveltyRank(const NoveltyParams& p, EvaluatorPtr partition, size_t num_partitions)
      : NoveltyRank(p, p.remember_ranks),
        partition_(std::move(partition)),
        tables_(p.num_atoms, p.width, num_partitions, p.memory_bytes) {}

  uint64_t Evaluate(const EvalState& s) override {
    const uint64_t part = partition_->Evaluate(s);
    return Keep(s.id, tables_.table(part).EvaluateAndRecord(s.bits, Fresh(s, part)));
  }
  uint64_t Reevaluate(const EvalState& s) override {
    if (remember_) return ranks_[s.id];
    const uint64_t part = partition_->Evaluate(s);
    return tables_.table(part).Evaluate(s.bits, Fresh(s, part));
  }
  size_t MemoryBytes() const override { return tables_.MemoryBytes() + RanksBytes(); }

 private:
  // The parent's tuples are in the child's table only when their partitions agree.
  const uint64_t* Fresh(const EvalState& s, uint64_t part) {
    if (s.parent == nullptr || partition_->Evaluate(*s.parent) != part) return nullptr;
    return FreshFromParent(s);
  }

  EvaluatorPtr partition_;
  PartitionedNovelty tables_;
};

}  // namespace

std::unique_ptr<Evaluator> NoveltyEvaluator(const NoveltyParams& params) {
  return std::make_unique<Novelty>(params);
}

std::unique_ptr<Evaluator> PartitionedNoveltyEvaluator(const NoveltyParams& params,
                                                       EvaluatorPtr partition,
                                                       size_t num_partitions) {
  return std::make_unique<PartitionedNoveltyRank>(params, std::move(partition), num_partitions);
}

}  // namespace symbolizer::search
