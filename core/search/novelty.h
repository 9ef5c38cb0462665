// Novelty tables of width 1 and 2 over atom ids, the core of the width-based engines (IW, SIW,
// BFWS) and of the symbolizer engine's tie-breaking. The novelty rank of a state is the size of
// its smallest atom tuple that no recorded state contained: 1 (a new atom), 2 (a new pair of
// true atoms), or max_width + 1 when every tuple up to max_width was seen.
//
// Three tricks keep this cheap on PDDLGym domains, whose states carry hundreds of static
// "action literal" atoms:
//  - Delta evaluation: a successor's tuples that hold no atom it added w.r.t. its parent were all
//    in the parent; when the parent was recorded in the same table, only tuples with an added
//    atom ("fresh") can be new. Callers pass the fresh bits; nullptr means "all atoms fresh".
//  - Atoms true in every recorded state so far ("always" atoms, e.g. static facts) are kept out
//    of the pair table: a pair (a, b) with b always true was seen exactly when a was. When b
//    first goes false, its implied pairs are written out once.
//  - The pair table is indexed by compact ids given to atoms when they first appear outside the
//    "always" set, so its size follows the atoms that actually vary (a few hundred KB for
//    40-block PDDLGym states instead of megabytes), which keeps it in cache.
// Pairs are dense rows while they fit in the memory cap: row a is the bitset of compact ids seen
// together with a, so "does atom a form a new pair in state S" is a word-wise S & ~row(a)
// instead of one bit lookup per atom of S. Above the cap they move to a hash set of pair keys
// with an entry cap; once that cap is hit further pairs are no longer recorded (states may then
// look novel at width 2 that are not: IW prunes less, it never prunes wrongly) and saturated()
// reports it.
#ifndef SYMBOLIZER_CORE_SEARCH_NOVELTY_H_
#define SYMBOLIZER_CORE_SEARCH_NOVELTY_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "absl/container/flat_hash_set.h"

namespace symbolizer::search {

class NoveltyTable {
 public:
  // `max_width` is 1 or 2. `max_pair_bytes` caps the memory of the pair table; the hashed form
  // holds up to `max_hashed_pairs` pairs (0: as many as fit in max_pair_bytes).
  NoveltyTable(size_t num_atoms, int max_width, size_t max_pair_bytes, size_t max_hashed_pairs = 0);

  int max_width() const { return max_width_; }
  // The novelty rank of `state` (1..max_width+1) against the recorded states, looking only at
  // tuples with an atom in `fresh` (nullptr: every atom). Both are packed bit arrays.
  int Evaluate(const uint64_t* state, const uint64_t* fresh) const;
  // Records every tuple of `state`; tuples without a fresh atom must already be recorded.
  void Record(const uint64_t* state, const uint64_t* fresh);
  // Evaluate, then Record when the state is novel (a non-novel state adds no tuple).
  int EvaluateAndRecord(const uint64_t* state, const uint64_t* fresh) {
    const int rank = Evaluate(state, fresh);
    if (rank <= max_width_) Record(state, fresh);
    return rank;
  }

  bool dense() const { return dense_; }
  bool saturated() const { return saturated_; }
  size_t MemoryBytes() const;

 private:
  static constexpr uint32_t kNoId = 0xffffffffu;
  static uint64_t PairIndex(uint32_t a, uint32_t b) {
    const uint64_t hi = a > b ? a : b, lo = a > b ? b : a;
    return hi * (hi - 1) / 2 + lo;
  }
  uint64_t* Row(uint32_t c) { return pairs_.data() + size_t{c} * stride_; }
  const uint64_t* Row(uint32_t c) const { return pairs_.data() + size_t{c} * stride_; }
  // Both directions of a pair of compact ids.
  void SetPair(uint32_t a, uint32_t b) {
    if (dense_) {
      Row(a)[b >> 6] |= uint64_t{1} << (b & 63);
      Row(b)[a >> 6] |= uint64_t{1} << (a & 63);
      return;
    }
    SetHashedPair(PairIndex(a, b));
  }
  void SetHashedPair(uint64_t i);
  uint32_t AssignCompact(uint32_t atom);
  void MoveToHashed();
  // Compact ids of the atoms of (state & mask & ~always), into `out`.
  void LooseIds(const uint64_t* state, const uint64_t* mask, std::vector<uint32_t>& out) const;
  // `ids` as a bitset over compact ids (stride_ words), into `out`.
  void IdBits(const std::vector<uint32_t>& ids, std::vector<uint64_t>& out) const;

  size_t num_atoms_;
  size_t words_;
  int max_width_;
  size_t max_pair_bytes_;
  bool dense_ = true;
  bool saturated_ = false;
  size_t max_hashed_pairs_;
  int64_t recorded_ = 0;
  std::vector<uint64_t> seen1_;
  std::vector<uint64_t> always_;   // atoms true in every recorded state
  std::vector<uint32_t> compact_;  // atom -> compact id (kNoId until seen outside "always")
  uint32_t num_compact_ = 0;
  std::vector<uint64_t> pairs_;  // dense rows, stride_ words each, one per compact id
  size_t stride_ = 0;            // words per row: room for 64 * stride_ compact ids
  absl::flat_hash_set<uint64_t> hashed_pairs_;
  mutable std::vector<uint32_t> scratch_all_, scratch_fresh_;
  mutable std::vector<uint64_t> scratch_bits_;
};

// One table per partition key (BFWS: the goal count), created on first use; they share one
// memory cap.
class PartitionedNovelty {
 public:
  PartitionedNovelty(size_t num_atoms, int max_width, size_t num_partitions, size_t max_bytes);
  NoveltyTable& table(size_t partition);
  size_t MemoryBytes() const;

 private:
  size_t num_atoms_;
  int max_width_;
  size_t per_table_bytes_;
  std::vector<std::unique_ptr<NoveltyTable>> tables_;
};

// fresh = child & ~parent, word by word.
inline void FreshBits(const uint64_t* child, const uint64_t* parent, size_t words, uint64_t* out) {
  for (size_t i = 0; i < words; ++i) out[i] = child[i] & ~parent[i];
}

}  // namespace symbolizer::search

#endif  // SYMBOLIZER_CORE_SEARCH_NOVELTY_H_
