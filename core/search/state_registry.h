// StateRegistry: the set of states a search has stored, as packed bits in a chunked arena (large
// contiguous blocks that never move, so growing never copies states and pointers to stored bits
// stay valid), with an open-addressing hash table of state ids. A stored state costs
// words_per_state * 8 bytes of arena plus 8 bytes per table slot (load factor at most 1/2);
// the engines keep their per-node information (parent, action, g, ...) in ChunkedVectors
// indexed by the same dense ids, handed out in insertion order, so iteration order never
// depends on hash values.
#ifndef SYMBOLIZER_CORE_SEARCH_STATE_REGISTRY_H_
#define SYMBOLIZER_CORE_SEARCH_STATE_REGISTRY_H_

#include <cstdint>
#include <cstring>
#include <memory>
#include <type_traits>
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

// Large arena blocks: 2 MB aligned and marked for transparent huge pages when they are at least
// that big, so first touching them costs one page fault per 2 MB instead of one per 4 KB (page
// faults were a fifth of a 40-block search's time). Freed with std::free.
void* AllocateArenaBlock(size_t bytes);
struct ArenaBlockFree {
  void operator()(void* p) const;
};
template <typename T>
using ArenaBlock = std::unique_ptr<T[], ArenaBlockFree>;
template <typename T>
ArenaBlock<T> MakeArenaBlock(size_t n) {
  return ArenaBlock<T>(static_cast<T*>(AllocateArenaBlock(n * sizeof(T))));
}

// A vector whose elements never move: fixed-size chunks, allocated as needed.
template <typename T, size_t kChunkBits = 16>
class ChunkedVector {
 public:
  static constexpr size_t kChunk = size_t{1} << kChunkBits;
  size_t size() const { return size_; }
  T& operator[](size_t i) { return chunks_[i >> kChunkBits][i & (kChunk - 1)]; }
  const T& operator[](size_t i) const { return chunks_[i >> kChunkBits][i & (kChunk - 1)]; }
  void push_back(const T& v) {
    if ((size_ & (kChunk - 1)) == 0 && (size_ >> kChunkBits) == chunks_.size()) {
      chunks_.push_back(MakeArenaBlock<T>(kChunk));
      std::uninitialized_value_construct_n(chunks_.back().get(), kChunk);
    }
    (*this)[size_++] = v;
  }
  void clear() {
    chunks_.clear();
    size_ = 0;
  }
  size_t MemoryBytes() const { return chunks_.size() * kChunk * sizeof(T); }

 private:
  static_assert(std::is_trivially_destructible_v<T>);
  std::vector<ArenaBlock<T>> chunks_;
  size_t size_ = 0;
};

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

  // The packed bits of state `id`; stable for the registry's lifetime.
  const uint64_t* bits(StateId id) const {
    return chunks_[id >> kChunkBits].get() + size_t{id & (kChunkStates - 1)} * words_;
  }
  absl::Span<const uint64_t> span(StateId id) const { return {bits(id), words_}; }

  // Bytes held by the arena and the table (allocated, not just used).
  size_t MemoryBytes() const {
    return chunks_.size() * kChunkStates * words_ * sizeof(uint64_t) +
           table_.capacity() * sizeof(uint64_t);
  }

 private:
  static constexpr size_t kChunkBits = 14;
  static constexpr size_t kChunkStates = size_t{1} << kChunkBits;
  // A slot holds (id + 1) in the low 32 bits and the hash's high 32 bits above; 0 is empty.
  // The table index comes from those same high bits, so growing never rereads the states.
  static uint64_t MakeSlot(StateId id, uint64_t hash) {
    return (hash & 0xffffffff00000000ull) | (uint64_t{id} + 1);
  }
  size_t Index(uint64_t hash_high) const { return (hash_high >> 32) & mask_; }
  void Grow();

  size_t words_;
  size_t size_ = 0;
  std::vector<ArenaBlock<uint64_t>> chunks_;
  std::vector<uint64_t> table_;
  size_t mask_ = 0;
};

}  // namespace symbolizer::search

#endif  // SYMBOLIZER_CORE_SEARCH_STATE_REGISTRY_H_
