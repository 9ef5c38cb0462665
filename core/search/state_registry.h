// StateRegistry: the set of states a search has stored, with an open-addressing hash table of
// state ids. Only what can change in a state is stored:
//  - a task's static atoms (no action changes them; PDDLGym's action literals are half of a
//    Blocksworld state) are the same in every state a search reaches from its start, so they
//    are kept once, from the first state stored, and put back by Unpack;
//  - when the world names mutex groups (sets of atoms of which at most one holds), each group
//    is packed into one field of as few bits as its atoms need (a 20-block state's 441 fluent
//    atoms in 121 bits, 2 words instead of 7), with the other atoms one bit each; otherwise the
//    words holding varying atoms are stored as they are.
// A state that breaks a group or changes a static atom (a world that misstated them) is stored
// apart, whole, so nothing is lost or confused. Two storage forms for the stored words:
//  - raw: in a chunked arena (large contiguous blocks that never move, so growing never copies
//    states): 8 bytes per stored word per state (packed: per 4-byte unit it fills, 4);
//  - interned: cut into blocks of 4 words, each block position with its own table of the
//    distinct blocks seen there; a state is its block ids (4 bytes per block). Encoding a
//    successor reuses its parent's ids for the blocks it shares with it, so only the blocks an
//    action changed are looked up.
// Plus 8 bytes per table slot (load factor 1/2 to 3/4). The engines keep their per-node
// information (parent, action, g, ...) in ChunkedVectors indexed by the same dense ids, handed
// out in insertion order, so iteration order never depends on hash values.
#ifndef SYMBOLIZER_CORE_SEARCH_STATE_REGISTRY_H_
#define SYMBOLIZER_CORE_SEARCH_STATE_REGISTRY_H_

#include <cstdint>
#include <cstring>
#include <memory>
#include <new>
#include <type_traits>
#include <vector>

#include "absl/types/span.h"
#include "core/task/task.h"

namespace symbolizer::search {

using StateId = uint32_t;
inline constexpr StateId kNoState = 0xffffffffu;

// A fast 64-bit hash of a packed state (deterministic, unsalted). Four independent lanes, so
// a 53-word state is a chain of 14 multiplies rather than 53.
inline uint64_t HashBits(const uint64_t* bits, size_t words) {
  constexpr uint64_t kMul = 0xff51afd7ed558ccdull;
  uint64_t a = 0x9e3779b97f4a7c15ull ^ words, b = 0xc2b2ae3d27d4eb4full, c = 0x165667b19e3779f9ull,
           d = 0x27d4eb2f165667c5ull;
  size_t i = 0;
  for (; i + 4 <= words; i += 4) {
    a = (a ^ bits[i]) * kMul;
    b = (b ^ bits[i + 1]) * kMul;
    c = (c ^ bits[i + 2]) * kMul;
    d = (d ^ bits[i + 3]) * kMul;
    a ^= a >> 32;
    b ^= b >> 32;
    c ^= c >> 32;
    d ^= d >> 32;
  }
  for (; i < words; ++i) {
    a = (a ^ bits[i]) * kMul;
    a ^= a >> 32;
  }
  uint64_t h = a;
  h = (h ^ b) * kMul;
  h ^= h >> 32;
  h = (h ^ c) * kMul;
  h ^= h >> 32;
  h = (h ^ d) * 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 29;
  return h;
}

// Large arena blocks: with `huge_pages`, 2 MB aligned (rounded up to whole 2 MB) and marked for
// transparent huge pages when they are at least 1 MB, so first touching them costs one page
// fault per 2 MB instead of one per 4 KB (page faults were a fifth of a 40-block search's time;
// raw chunks of 14-word states are 1.8 MB). A structure's first chunk goes without: a huge page
// is zeroed whole when first touched, which dominated small searches (a 6-step plan expands ~30
// states), so only a search that outgrows its first chunk pays for huge pages. Freed with
// std::free.
void* AllocateArenaBlock(size_t bytes, bool huge_pages);
struct ArenaBlockFree {
  void operator()(void* p) const;
};
template <typename T>
using ArenaBlock = std::unique_ptr<T[], ArenaBlockFree>;
template <typename T>
ArenaBlock<T> MakeArenaBlock(size_t n, bool huge_pages = true) {
  return ArenaBlock<T>(static_cast<T*>(AllocateArenaBlock(n * sizeof(T), huge_pages)));
}

// Chunk bits giving chunks of at least 2 MB of T (so they get huge pages) and at least 2^16
// elements.
template <typename T>
constexpr size_t HugeChunkBits() {
  size_t bits = 16;
  while ((size_t{1} << bits) * sizeof(T) < (size_t{2} << 20)) ++bits;
  return bits;
}

// A vector whose elements never move: fixed-size chunks, allocated as needed.
template <typename T, size_t kChunkBits = HugeChunkBits<T>()>
class ChunkedVector {
 public:
  static constexpr size_t kChunk = size_t{1} << kChunkBits;
  size_t size() const { return size_; }
  T& operator[](size_t i) { return chunks_[i >> kChunkBits][i & (kChunk - 1)]; }
  const T& operator[](size_t i) const { return chunks_[i >> kChunkBits][i & (kChunk - 1)]; }
  void push_back(const T& v) {
    if ((size_ & (kChunk - 1)) == 0 && (size_ >> kChunkBits) == chunks_.size()) {
      chunks_.push_back(MakeArenaBlock<T>(kChunk, /*huge_pages=*/!chunks_.empty()));
    }
    // Constructed one element at a time: touching a whole new chunk up front is what costs.
    new (&(*this)[size_++]) T(v);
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

// Dense ids in an open-addressing table: a slot holds (id + 1) in the low 32 bits and the hash's
// high 32 bits above (0 is empty); the index comes from those same bits (scaled to the table's
// size, so the order of slots follows the hash's), so growing never rereads the stored items.
// Load factor at most 3/4: the slots' tags make the longer probes of linear probing cheap (8
// slots a cache line), and at most 1/2 (a 2-4x table) cost 6-15 bytes per stored state more for
// no speed measured (blocks-40-s2 gbfs: 104.6 -> 89.6 B at 400 k expansions; expansions per
// second within noise on Blocks 20-40 and Hanoi 12). Growing by half keeps the load above 1/2,
// where doubling let it fall to 3/8 (21 bytes per state just after).
class IdTable {
 public:
  IdTable() { Allocate(1024); }
  // The id whose item `is_equal(id)` accepts among those stored under `hash`, or kNoState.
  template <typename Eq>
  StateId Find(uint64_t hash, Eq&& is_equal) const {
    const uint64_t tag = hash & kHigh;
    for (size_t i = Index(tag);; i = Next(i)) {
      const uint64_t slot = slots_.get()[i];
      if (slot == 0) return kNoState;
      if ((slot & kHigh) == tag) {
        const StateId id = static_cast<StateId>((slot & 0xffffffffull) - 1);
        if (is_equal(id)) return id;
      }
    }
  }
  // Starts loading the slot `hash` probes first.
  void Prefetch(uint64_t hash) const { __builtin_prefetch(slots_.get() + Index(hash & kHigh)); }
  // Adds `id` (the table's `count`-th item, counting from 1) under `hash`.
  void Insert(uint64_t hash, StateId id, size_t count) {
    if (count * 4 > size_ * 3) Grow();
    uint64_t* slots = slots_.get();
    size_t i = Index(hash);
    while (slots[i] != 0) i = Next(i);
    slots[i] = (hash & kHigh) | (uint64_t{id} + 1);
  }
  size_t MemoryBytes() const { return size_ * sizeof(uint64_t); }

 private:
  static constexpr uint64_t kHigh = 0xffffffff00000000ull;
  size_t Index(uint64_t hash_high) const {
    return static_cast<size_t>((static_cast<unsigned __int128>(hash_high >> 32) * size_) >> 32);
  }
  size_t Next(size_t i) const { return i + 1 == size_ ? 0 : i + 1; }
  void Allocate(size_t num_slots);  // zeroed
  void Grow();

  ArenaBlock<uint64_t> slots_;  // large tables on huge pages, like the arena
  size_t size_ = 0;
};

enum class StateStorage {
  kRaw,       // the stored words as they are
  kInterned,  // block ids; read a state with Unpack
  kAuto,      // by StorageFor the number of stored words
};

class StateRegistry {
 public:
  // States of `words_per_state` words. `static_mask` (empty, or words_per_state words): the bits
  // that are the same in every state stored, those of atoms no action changes; they are not
  // stored. `groups`: atoms (state bits) of which at most one holds in a state; packed when that
  // stores fewer words (a group's static atoms and atoms already in an earlier group are left
  // out of it).
  StateRegistry(size_t words_per_state, StateStorage storage,
                absl::Span<const uint64_t> static_mask = {},
                absl::Span<const std::vector<AtomId>> groups = {});
  // The registry for a search on `task`: its static atoms (and the padding past its last atom)
  // left out, its mutex groups packed (those its initial state breaks left out), storage by
  // StorageFor the words left.
  static StateRegistry ForTask(const TaskInfo& task);
  // Interned for states of 16 stored words (128 bytes) or more, raw below: interning costs a
  // block table lookup per changed block, which smaller states do not repay (A* on 15 PDDLGym
  // blocks, 8 words: half the expansions per second interned, and no less memory).
  static StateStorage StorageFor(size_t stored_words) {
    return stored_words >= 16 ? StateStorage::kInterned : StateStorage::kRaw;
  }

  size_t words_per_state() const { return state_words_; }
  size_t stored_words() const { return words_; }
  size_t size() const { return size_; }
  bool interned() const { return blocks_ != 0; }
  bool packed() const { return !fields_.empty(); }
  // States stored apart, whole: they broke a group or changed a static atom.
  size_t stored_apart() const { return apart_ != nullptr ? apart_->ids.size() : 0; }

  // The id of the stored state equal to `bits`, or kNoState. `similar`: a stored state likely to
  // share most blocks with `bits` (its parent), which makes interned encoding cheaper; kNoState
  // for none. Keeps a copy of the state's stored words for InsertMissed.
  StateId Find(const uint64_t* bits, StateId similar = kNoState);
  // Prepares a Find of each of the `count` states at `states` (one after another,
  // words_per_state words each; with `similar`): packs and hashes them and starts loading the
  // table slots they probe first, so that an engine overlaps the cache misses of a parent's
  // successors before looking them up with FindPrefetched.
  void Prefetch(const uint64_t* states, size_t count, StateId similar = kNoState);
  // Find of state `i` of the last Prefetch, whose states must not have changed since.
  StateId FindPrefetched(size_t i);
  // Stores the state the last Find did not find (nothing stored since) and returns its new id,
  // reusing that Find's hash and encoding.
  StateId InsertMissed();
  // Stores `bits`, which must not be stored yet, and returns its new id.
  StateId Insert(const uint64_t* bits, StateId similar = kNoState);
  // Find, then InsertMissed when absent; `inserted` tells which happened.
  StateId FindOrInsert(const uint64_t* bits, bool& inserted, StateId similar = kNoState);

  // Writes the words_per_state words of state `id` to `out`.
  void Unpack(StateId id, uint64_t* out) const;

  // Bytes held by the arena, the block tables, the state table, the states stored apart and the
  // packing's codes (allocated, not just used).
  size_t MemoryBytes() const;

 private:
  static constexpr size_t kRawChunkBits = 14;
  static constexpr size_t kRawChunkStates = size_t{1} << kRawChunkBits;
  // Interned keys: a first chunk of 2^12 states (small searches stay small), then chunks of
  // 2^16 states, 2 MB or more (huge pages) from 8 blocks up; 2^14-state chunks came from malloc
  // and faulted in every 4 KB page (7 % of a 40-block search's time).
  static constexpr size_t kFirstKeyStates = size_t{1} << 12;
  static constexpr size_t kKeyChunkBits = 16;
  static constexpr size_t kKeyChunkStates = size_t{1} << kKeyChunkBits;
  static constexpr size_t kBlockWords = 4;

  // The distinct blocks seen at one block position. Values live in chunks that never move (a
  // small first one, then 2 MB ones on huge pages): a growing vector copied them and faulted
  // in every new 4 KB page.
  struct BlockTable {
    static constexpr size_t kFirstBlocks = 1024;
    static constexpr size_t kChunkBits = 16;  // 2^16 blocks of 32 bytes: 2 MB
    ArenaBlock<uint64_t> first;
    std::vector<ArenaBlock<uint64_t>> chunks;
    size_t count = 0;
    IdTable ids;
    const uint64_t* value(uint32_t id) const {
      if (id < kFirstBlocks) return first.get() + size_t{id} * kBlockWords;
      const size_t i = id - kFirstBlocks;
      return chunks[i >> kChunkBits].get() + (i & ((size_t{1} << kChunkBits) - 1)) * kBlockWords;
    }
    size_t size() const { return count; }
    void Append(const uint64_t* block);
    size_t MemoryBytes() const;
  };

  const uint32_t* key(StateId id) const { return KeySlot(id); }
  uint32_t* KeySlot(StateId id) const {  // the chunks' memory, not the registry's members
    if (id < kFirstKeyStates) return key_chunks_[0].get() + size_t{id} * blocks_;
    const size_t i = id - kFirstKeyStates;
    return key_chunks_[1 + (i >> kKeyChunkBits)].get() + (i & (kKeyChunkStates - 1)) * blocks_;
  }
  // Raw storage: raw_bytes_ bytes a state (stored words, or the 4-byte units packing fills).
  uint8_t* raw(StateId id) const {  // the chunks' memory, not the registry's members
    return reinterpret_cast<uint8_t*>(raw_chunks_[id >> kRawChunkBits].get()) +
           size_t{id & (kRawChunkStates - 1)} * raw_bytes_;
  }
  size_t RawChunkWords() const { return (kRawChunkStates * raw_bytes_ + 7) / 8; }
  // Where a packed atom's field is, and the value in it that says the atom holds.
  struct AtomCode {
    uint32_t word = 0;
    uint8_t shift = 0;
    uint8_t width = 0;
    uint32_t value = 0;
  };
  // A packed field: value v > 0 says atom field_atoms_[first + v - 1] holds.
  struct Field {
    uint32_t word = 0;
    uint8_t shift = 0;
    uint8_t width = 0;
    uint32_t first = 0;
  };
  static uint64_t FieldMask(uint8_t width) { return (uint64_t{1} << width) - 1; }
  // Sets atom `c`'s field in the packed words `out`; false when it holds another atom already.
  static bool SetField(const AtomCode& c, uint64_t* out) {
    if (((out[c.word] >> c.shift) & FieldMask(c.width)) != 0) return false;
    out[c.word] |= uint64_t{c.value} << c.shift;
    return true;
  }
  // Lays out the packing when it stores fewer bytes than `selected` whole words.
  void Pack(absl::Span<const std::vector<AtomId>> groups, size_t selected);
  // States stored apart: their ids (ascending), whole bits and a table of them by hash.
  struct Apart {
    std::vector<StateId> ids;
    std::vector<uint64_t> bits;
    IdTable table;
    std::vector<uint64_t> query;  // the last Find's state
    uint64_t query_hash = 0;
  };
  // The whole bits of state `id` if it is stored apart, else null.
  const uint64_t* ApartBits(StateId id) const;
  StateId FindApart(const uint64_t* bits);
  // Block p of the stored words `bits`, zero-padded past the last word.
  const uint64_t* Block(const uint64_t* bits, size_t p, uint64_t* pad) const;
  // Block ids of query_ into key_, blocks [encoded_, blocks_). Without `insert`, stops and
  // returns false at a block never stored at its position (then no stored state equals it).
  bool Encode(StateId similar, bool insert);
  // The rest of a Find once query_ and query_hash_ hold the state's stored words and hash.
  StateId Lookup();
  void FixStatics(const uint64_t* bits);  // fixed_ from the first state
  bool Equal(StateId id) const;
  // Writes the stored words of the state `bits` to `out` (stored_words() words); false when they
  // cannot stand for it (it breaks a group or changes a static atom: store it apart). `similar`: as
  // for Find (packing then changes only the fields of the atoms that differ from it).
  bool StoredWords(const uint64_t* bits, StateId similar, uint64_t* out) const;
  bool PackWhole(const uint64_t* bits, uint64_t* out) const;
  bool PackFromReference(const uint64_t* bits, uint64_t* out) const;
  // Makes stored state `id` the reference the packing of its successors starts from; false
  // when it is stored apart.
  bool LoadReference(StateId id) const;
  bool UnstoredWordsMatch(const uint64_t* bits) const;  // with fixed_
  // The stored words of state `id` (interned: written to the recent ring; raw ending mid-word:
  // copied, zero-padded).
  const uint64_t* Stored(StateId id) const;
  // Writes the stored words `stored` of a state into its full words `out`.
  void Expand(const uint64_t* stored, uint64_t* out) const;

  size_t state_words_;  // words of a state
  size_t words_;        // words of it stored
  // Per word, the bits that may change; the others' values, from the first state stored.
  std::vector<uint64_t> varying_;
  std::vector<uint64_t> fixed_;
  // Not packed: which words are stored (empty: all, in order).
  std::vector<uint32_t> stored_;
  // Packed: each varying bit's code, the fields and their atoms.
  std::vector<AtomCode> codes_;
  std::vector<Field> fields_;
  std::vector<AtomId> field_atoms_;
  // Packed: the state the packing of a successor starts from (its id, bits and stored words).
  mutable StateId ref_id_ = kNoState;
  mutable std::vector<uint64_t> ref_bits_, ref_stored_;
  std::unique_ptr<Apart> apart_;  // made by the first state stored apart
  // The state of the last Find: its stored words, hash and whether InsertMissed may store it
  // (and whether apart).
  std::vector<uint64_t> query_;
  uint64_t query_hash_ = 0;
  StateId query_similar_ = kNoState;
  bool query_missed_ = false;
  bool query_apart_ = false;
  // The last Prefetch: its states, their stored words (whether they fit) and hashes.
  const uint64_t* prefetched_states_ = nullptr;
  StateId prefetched_similar_ = kNoState;
  std::vector<uint64_t> prefetched_;
  std::vector<char> prefetched_fits_;
  std::vector<uint64_t> prefetched_hash_;
  size_t blocks_ = 0;  // 0: raw storage
  size_t size_ = 0;
  IdTable table_;
  std::vector<ArenaBlock<uint64_t>> raw_chunks_;
  size_t raw_bytes_ = 0;
  mutable std::vector<uint64_t> raw_words_;  // Stored's copy of a state whose bytes end mid-word
  std::vector<ArenaBlock<uint32_t>> key_chunks_;
  std::vector<BlockTable> block_tables_;
  // The states last unpacked (ids and bits, a small ring): an engine passes a just-expanded
  // parent as `similar`, so its children are compared with it here, in cache, instead of
  // through its block ids in the block tables.
  static constexpr size_t kRecent = 8;
  const uint64_t* RecentBits(StateId id) const;
  mutable StateId recent_ids_[kRecent];
  mutable std::vector<uint64_t> recent_bits_;
  mutable size_t recent_next_ = 0;
  std::vector<uint32_t> pending_;  // Encode's scratch: blocks to look up and their hashes
  std::vector<uint64_t> pending_hash_;
  std::vector<uint32_t> key_;  // the encoding of query_, its first `encoded_` blocks
  size_t encoded_ = 0;
};

}  // namespace symbolizer::search

#endif  // SYMBOLIZER_CORE_SEARCH_STATE_REGISTRY_H_
