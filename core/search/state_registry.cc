#include "core/search/state_registry.h"

#include <sys/mman.h>

#include <algorithm>
#include <cassert>
#include <cstdlib>

namespace symbolizer::search {

void* AllocateArenaBlock(size_t bytes, bool huge_pages) {
  constexpr size_t kHugePage = size_t{2} << 20;
  void* p = nullptr;
  if (huge_pages &&
      bytes >= kHugePage / 2) {  // rounding up 1-2 MB wastes less than the 4 KB faults cost
    const size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    p = std::aligned_alloc(kHugePage, rounded);
    if (p != nullptr) madvise(p, rounded, MADV_HUGEPAGE);  // a hint; failure is harmless
  } else {
    p = std::malloc(bytes);
  }
  // Out of memory: end the program as a failed plain allocation would (we do not use exceptions).
  if (p == nullptr) std::abort();
  return p;
}

void ArenaBlockFree::operator()(void* p) const { std::free(p); }

void IdTable::Allocate(size_t num_slots) {
  slots_ = MakeArenaBlock<uint64_t>(num_slots);
  std::memset(slots_.get(), 0, num_slots * sizeof(uint64_t));
  mask_ = num_slots - 1;
}

void IdTable::Grow() {
  ArenaBlock<uint64_t> old = std::move(slots_);
  const size_t old_slots = mask_ + 1;
  Allocate(old_slots * 2);
  uint64_t* slots = slots_.get();
  for (size_t j = 0; j < old_slots; ++j) {
    const uint64_t slot = old.get()[j];
    if (slot == 0) continue;
    size_t i = Index(slot);
    while (slots[i] != 0) i = (i + 1) & mask_;
    slots[i] = slot;
  }
}

void StateRegistry::BlockTable::Append(const uint64_t* block) {
  uint64_t* slot;
  if (count < kFirstBlocks) {
    if (!first) first = MakeArenaBlock<uint64_t>(kFirstBlocks * kBlockWords);
    slot = first.get() + count * kBlockWords;
  } else {
    const size_t i = count - kFirstBlocks;
    if ((i >> kChunkBits) == chunks.size()) {
      chunks.push_back(MakeArenaBlock<uint64_t>((size_t{1} << kChunkBits) * kBlockWords));
    }
    slot = chunks.back().get() + (i & ((size_t{1} << kChunkBits) - 1)) * kBlockWords;
  }
  std::memcpy(slot, block, kBlockWords * sizeof(uint64_t));
  ++count;
}

size_t StateRegistry::BlockTable::MemoryBytes() const {
  const size_t blocks = (first ? kFirstBlocks : 0) + chunks.size() * (size_t{1} << kChunkBits);
  return blocks * kBlockWords * sizeof(uint64_t) + ids.MemoryBytes();
}

StateRegistry::StateRegistry(size_t words_per_state, StateStorage storage,
                             absl::Span<const uint64_t> static_mask)
    : state_words_(words_per_state) {
  std::fill(std::begin(recent_ids_), std::end(recent_ids_), kNoState);
  if (!static_mask.empty()) {
    for (size_t w = 0; w < words_per_state; ++w) {
      if (static_mask[w] != ~uint64_t{0}) stored_.push_back(static_cast<uint32_t>(w));
    }
    if (stored_.size() == words_per_state) stored_.clear();  // nothing to leave out
  }
  words_ = stored_.empty() ? words_per_state : stored_.size();
  query_.assign(words_, 0);
  prefetch_.assign(words_, 0);
  if (storage == StateStorage::kInterned && words_ > 0) {
    blocks_ = (words_ + kBlockWords - 1) / kBlockWords;
    block_tables_.resize(blocks_);
    key_.resize(blocks_);
    pending_.resize(blocks_);
    pending_hash_.resize(blocks_);
    recent_bits_.assign(kRecent * blocks_ * kBlockWords, 0);
  }
}

StateRegistry StateRegistry::ForTask(const TaskInfo& task) {
  const size_t words = task.words_per_state();
  std::vector<uint64_t> mask(words, 0);
  for (AtomId a : task.static_atoms) {
    if (a < task.atoms.size()) mask[a >> 6] |= uint64_t{1} << (a & 63);
  }
  // Padding past the last atom is 0 in every state.
  for (size_t bit = task.atoms.size(); bit < words * 64; ++bit) {
    mask[bit >> 6] |= uint64_t{1} << (bit & 63);
  }
  size_t stored = 0;
  for (uint64_t m : mask) stored += m != ~uint64_t{0};
  return StateRegistry(words, StorageFor(stored), mask);
}

const uint64_t* StateRegistry::RecentBits(StateId id) const {
  for (size_t i = 0; i < kRecent; ++i) {
    if (recent_ids_[i] == id) return recent_bits_.data() + i * blocks_ * kBlockWords;
  }
  return nullptr;
}

const uint64_t* StateRegistry::Block(const uint64_t* bits, size_t p, uint64_t* pad) const {
  const size_t first = p * kBlockWords;
  if (first + kBlockWords <= words_) return bits + first;
  for (size_t w = 0; w < kBlockWords; ++w) pad[w] = first + w < words_ ? bits[first + w] : 0;
  return pad;
}

bool StateRegistry::Encode(StateId similar, bool insert) {
  const uint64_t* bits = query_.data();
  const uint32_t* like = similar != kNoState ? key(similar) : nullptr;
  const uint64_t* like_bits = like != nullptr ? RecentBits(similar) : nullptr;
  constexpr size_t kBlockBytes = kBlockWords * sizeof(uint64_t);
  uint64_t pad[kBlockWords];
  // First the blocks that differ from `similar`'s, their table slots prefetched together so
  // the misses overlap; then their lookups.
  size_t pending = 0;
  for (size_t p = encoded_; p < blocks_; ++p) {
    const uint64_t* block = Block(bits, p, pad);
    if (like != nullptr) {
      const uint64_t* old =
          like_bits != nullptr ? like_bits + p * kBlockWords : block_tables_[p].value(like[p]);
      if (std::memcmp(old, block, kBlockBytes) == 0) {
        key_[p] = like[p];
        continue;
      }
    }
    const uint64_t h = HashBits(block, kBlockWords);
    block_tables_[p].ids.Prefetch(h);
    pending_[pending] = static_cast<uint32_t>(p);
    pending_hash_[pending++] = h;
  }
  for (size_t i = 0; i < pending; ++i) {
    const size_t p = pending_[i];
    BlockTable& t = block_tables_[p];
    const uint64_t* block = Block(bits, p, pad);
    const uint64_t h = pending_hash_[i];
    StateId id =
        t.ids.Find(h, [&](StateId b) { return std::memcmp(t.value(b), block, kBlockBytes) == 0; });
    if (id == kNoState) {
      if (!insert) {
        encoded_ = p;  // the blocks before p are encoded; Insert resumes here
        return false;
      }
      id = static_cast<StateId>(t.size());
      t.Append(block);
      t.ids.Insert(h, id, t.size());
    }
    key_[p] = id;
  }
  encoded_ = blocks_;
  return true;
}

bool StateRegistry::Equal(StateId id) const {
  if (blocks_ == 0) return std::memcmp(raw(id), query_.data(), words_ * sizeof(uint64_t)) == 0;
  return std::memcmp(key(id), key_.data(), blocks_ * sizeof(uint32_t)) == 0;
}

void StateRegistry::StoredWords(const uint64_t* bits, uint64_t* out) const {
  if (stored_.empty()) {
    std::memcpy(out, bits, words_ * sizeof(uint64_t));
    return;
  }
  for (size_t i = 0; i < words_; ++i) out[i] = bits[stored_[i]];
}

StateId StateRegistry::Find(const uint64_t* bits, StateId similar) {
  StoredWords(bits, query_.data());
  // A static word differing from the first state's: the world changed an atom it called
  // static, and this registry would confuse the state with another.
  assert(size_ == 0 || UnstoredWordsMatch(bits));
  if (size_ == 0) fixed_.assign(bits, bits + state_words_);
  query_hash_ = HashBits(query_.data(), words_);
  query_similar_ = similar;
  table_.Prefetch(query_hash_);
  if (blocks_ != 0) {
    encoded_ = 0;
    if (!Encode(similar, false)) {
      query_missed_ = true;
      return kNoState;
    }
  }
  const StateId id = table_.Find(query_hash_, [&](StateId id) { return Equal(id); });
  query_missed_ = id == kNoState;
  return id;
}

void StateRegistry::Prefetch(const uint64_t* states, size_t count, StateId similar) const {
  // Blocks equal to the just-unpacked parent's are not looked up; the others are.
  const uint64_t* like_bits = blocks_ != 0 && similar != kNoState ? RecentBits(similar) : nullptr;
  const uint64_t* stored = prefetch_.data();
  uint64_t pad[kBlockWords];
  for (size_t s = 0; s < count; ++s) {
    StoredWords(states + s * state_words_, prefetch_.data());
    table_.Prefetch(HashBits(stored, words_));
    for (size_t p = 0; p < blocks_; ++p) {
      const uint64_t* block = Block(stored, p, pad);
      if (like_bits != nullptr &&
          std::memcmp(like_bits + p * kBlockWords, block, kBlockWords * sizeof(uint64_t)) == 0) {
        continue;
      }
      block_tables_[p].ids.Prefetch(HashBits(block, kBlockWords));
    }
  }
}

StateId StateRegistry::InsertMissed() {
  assert(query_missed_);
  query_missed_ = false;
  const StateId id = static_cast<StateId>(size_);
  if (blocks_ == 0) {
    const size_t slot = size_ & (kRawChunkStates - 1);
    if (slot == 0) {
      raw_chunks_.push_back(
          MakeArenaBlock<uint64_t>(kRawChunkStates * words_, /*huge_pages=*/!raw_chunks_.empty()));
    }
    std::memcpy(raw_chunks_.back().get() + slot * words_, query_.data(), words_ * sizeof(uint64_t));
  } else {
    Encode(query_similar_, true);
    if (size_ == 0) key_chunks_.push_back(MakeArenaBlock<uint32_t>(kFirstKeyStates * blocks_));
    if (size_ >= kFirstKeyStates && ((size_ - kFirstKeyStates) & (kKeyChunkStates - 1)) == 0) {
      key_chunks_.push_back(MakeArenaBlock<uint32_t>(kKeyChunkStates * blocks_));
    }
    std::memcpy(KeySlot(id), key_.data(), blocks_ * sizeof(uint32_t));
  }
  ++size_;
  table_.Insert(query_hash_, id, size_);
  return id;
}

StateId StateRegistry::Insert(const uint64_t* bits, StateId similar) {
  [[maybe_unused]] const StateId found = Find(bits, similar);
  assert(found == kNoState);
  return InsertMissed();
}

StateId StateRegistry::FindOrInsert(const uint64_t* bits, bool& inserted, StateId similar) {
  StateId id = Find(bits, similar);
  inserted = id == kNoState;
  if (inserted) id = InsertMissed();
  return id;
}

bool StateRegistry::UnstoredWordsMatch(const uint64_t* bits) const {
  if (stored_.empty()) return true;  // every word is stored
  for (size_t w = 0, i = 0; w < state_words_; ++w) {
    if (i < words_ && stored_[i] == w) {
      ++i;
    } else if (bits[w] != fixed_[w]) {
      return false;
    }
  }
  return true;
}

void StateRegistry::Expand(const uint64_t* stored, uint64_t* out) const {
  if (stored_.empty()) {
    std::memcpy(out, stored, words_ * sizeof(uint64_t));
    return;
  }
  std::memcpy(out, fixed_.data(), state_words_ * sizeof(uint64_t));
  for (size_t i = 0; i < words_; ++i) out[stored_[i]] = stored[i];
}

void StateRegistry::Unpack(StateId id, uint64_t* out) const {
  if (blocks_ == 0) {
    Expand(raw(id), out);
    return;
  }
  const uint32_t* k = key(id);
  uint64_t* recent = recent_bits_.data() + recent_next_ * blocks_ * kBlockWords;
  recent_ids_[recent_next_] = id;
  recent_next_ = (recent_next_ + 1) % kRecent;
  for (size_t p = 0; p < blocks_; ++p) {
    std::memcpy(recent + p * kBlockWords, block_tables_[p].value(k[p]),
                kBlockWords * sizeof(uint64_t));
  }
  Expand(recent, out);
}

size_t StateRegistry::MemoryBytes() const {
  const size_t key_states =
      key_chunks_.empty() ? 0 : kFirstKeyStates + (key_chunks_.size() - 1) * kKeyChunkStates;
  size_t bytes = table_.MemoryBytes() +
                 raw_chunks_.size() * kRawChunkStates * words_ * sizeof(uint64_t) +
                 key_states * blocks_ * sizeof(uint32_t);
  for (const BlockTable& t : block_tables_) bytes += t.MemoryBytes();
  return bytes;
}

}  // namespace symbolizer::search
