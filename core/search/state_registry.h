// StateRegistry: the set of states a search has stored, as packed bits in one contiguous arena,
// with an open-addressing hash table of state ids. A stored state costs words_per_state * 8
// bytes of arena plus about 8 / load-factor bytes of table; the engines keep their per-node
// information (parent, action, g, ...) in parallel vectors indexed by the same dense ids, which
// are handed out in insertion order, so iteration order never depends on hash values.
#ifndef SYMBOLIZER_CORE_SEARCH_STATE_REGISTRY_H_
#define SYMBOLIZER_CORE_SEARCH_STATE_REGISTRY_H_

#include <cstdint>
#include <cstring>
#include <vector>

#include "absl/types/span.h"

namespace symbolizer::search {

using StateId = uint32_t;
inline constexpr StateId kNoState = 0xffffffffu;

// A fast 64-bit hash of a packed state (deterministic, unsalted).
inline uint64_t HashBits(const uint64_t* bits, size_t words) {
  uint64_t h = 0x9e3779b97f4a7c15ull ^ words;
  for (size_t i = 0; i < words; ++i) {
    h ^= bits[i];
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 32;
  }
  h *= 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 29;
  return h;
}

class StateRegistry {
 public:
  explicit StateRegistry(size_t words_per_state);

  size_t words_per_state() const { return words_; }
  size_t size() const { return size_; }

  // The id of the stored state equal to `bits`, or kNoState. `hash` is HashBits(bits).
  StateId Find(const uint64_t* bits, uint64_t hash) const;
  // Stores `bits` (which must not be stored yet) and returns its new id.
  StateId Insert(const uint64_t* bits, uint64_t hash);
  // Find, then Insert when absent; `inserted` tells which happened.
  StateId FindOrInsert(const uint64_t* bits, uint64_t hash, bool& inserted);

  // The packed bits of state `id`. Invalidated by the next Insert (the arena may move).
  const uint64_t* bits(StateId id) const { return arena_.data() + size_t{id} * words_; }
  absl::Span<const uint64_t> span(StateId id) const { return {bits(id), words_}; }

  // Bytes held by the arena and the table (capacity, not just use).
  size_t MemoryBytes() const {
    return arena_.capacity() * sizeof(uint64_t) + table_.capacity() * sizeof(uint64_t);
  }

 private:
  // A slot holds (id + 1) in the low 32 bits and the hash's high 32 bits above; 0 is empty.
  static uint64_t MakeSlot(StateId id, uint64_t hash) {
    return (hash & 0xffffffff00000000ull) | (uint64_t{id} + 1);
  }
  void Grow();

  size_t words_;
  size_t size_ = 0;
  std::vector<uint64_t> arena_;
  std::vector<uint64_t> table_;
  size_t mask_ = 0;
};

}  // namespace symbolizer::search

#endif  // SYMBOLIZER_CORE_SEARCH_STATE_REGISTRY_H_
