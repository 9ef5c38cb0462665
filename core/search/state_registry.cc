#include "core/search/state_registry.h"

#include <sys/mman.h>

#include <algorithm>
#include <cstdlib>

namespace symbolizer::search {

void* AllocateArenaBlock(size_t bytes) {
  constexpr size_t kHugePage = size_t{2} << 20;
  void* p = nullptr;
  if (bytes >= kHugePage) {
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

StateRegistry::StateRegistry(size_t words_per_state, StateStorage storage)
    : words_(words_per_state) {
  if (storage == StateStorage::kInterned && words_ > 0) {
    blocks_ = (words_ + kBlockWords - 1) / kBlockWords;
    block_tables_.resize(blocks_);
    key_.resize(blocks_);
  }
}

const uint64_t* StateRegistry::Block(const uint64_t* bits, size_t p, uint64_t* pad) const {
  const size_t first = p * kBlockWords;
  if (first + kBlockWords <= words_) return bits + first;
  for (size_t w = 0; w < kBlockWords; ++w) pad[w] = first + w < words_ ? bits[first + w] : 0;
  return pad;
}

bool StateRegistry::Encode(const uint64_t* bits, StateId similar, bool insert) {
  const uint32_t* like = similar != kNoState ? key(similar) : nullptr;
  uint64_t pad[kBlockWords];
  for (; encoded_ < blocks_; ++encoded_) {
    const size_t p = encoded_;
    BlockTable& t = block_tables_[p];
    const uint64_t* block = Block(bits, p, pad);
    if (like != nullptr &&
        std::memcmp(t.value(like[p]), block, kBlockWords * sizeof(uint64_t)) == 0) {
      key_[p] = like[p];
      continue;
    }
    const uint64_t h = HashBits(block, kBlockWords);
    StateId id = t.ids.Find(h, [&](StateId b) {
      return std::memcmp(t.value(b), block, kBlockWords * sizeof(uint64_t)) == 0;
    });
    if (id == kNoState) {
      if (!insert) return false;
      id = static_cast<StateId>(t.size());
      t.values.insert(t.values.end(), block, block + kBlockWords);
      t.ids.Insert(h, id, t.size());
    }
    key_[p] = id;
  }
  return true;
}

bool StateRegistry::Equal(StateId id, const uint64_t* bits) const {
  if (blocks_ == 0) return std::memcmp(this->bits(id), bits, words_ * sizeof(uint64_t)) == 0;
  return std::memcmp(key(id), key_.data(), blocks_ * sizeof(uint32_t)) == 0;
}

StateId StateRegistry::Find(const uint64_t* bits, uint64_t hash, StateId similar) {
  if (blocks_ != 0) {
    encoded_bits_ = bits;
    encoded_hash_ = hash;
    encoded_ = 0;
    if (!Encode(bits, similar, false)) return kNoState;
  }
  return table_.Find(hash, [&](StateId id) { return Equal(id, bits); });
}

StateId StateRegistry::Insert(const uint64_t* bits, uint64_t hash, StateId similar) {
  const StateId id = static_cast<StateId>(size_);
  const size_t slot = size_ & (kChunkStates - 1);
  if (blocks_ == 0) {
    if (slot == 0) raw_chunks_.push_back(MakeArenaBlock<uint64_t>(kChunkStates * words_));
    std::memcpy(raw_chunks_.back().get() + slot * words_, bits, words_ * sizeof(uint64_t));
  } else {
    if (bits != encoded_bits_ || hash != encoded_hash_) encoded_ = 0;
    Encode(bits, similar, true);
    if (slot == 0) key_chunks_.push_back(MakeArenaBlock<uint32_t>(kChunkStates * blocks_));
    std::memcpy(key_chunks_.back().get() + slot * blocks_, key_.data(), blocks_ * sizeof(uint32_t));
    encoded_bits_ = nullptr;
  }
  ++size_;
  table_.Insert(hash, id, size_);
  return id;
}

StateId StateRegistry::FindOrInsert(const uint64_t* bits, uint64_t hash, bool& inserted,
                                    StateId similar) {
  StateId id = Find(bits, hash, similar);
  inserted = id == kNoState;
  if (inserted) id = Insert(bits, hash, similar);
  return id;
}

void StateRegistry::Unpack(StateId id, uint64_t* out) const {
  if (blocks_ == 0) {
    std::memcpy(out, bits(id), words_ * sizeof(uint64_t));
    return;
  }
  const uint32_t* k = key(id);
  for (size_t p = 0; p < blocks_; ++p) {
    const size_t first = p * kBlockWords;
    const size_t n = std::min(kBlockWords, words_ - first);
    std::memcpy(out + first, block_tables_[p].value(k[p]), n * sizeof(uint64_t));
  }
}

size_t StateRegistry::MemoryBytes() const {
  size_t bytes = table_.MemoryBytes() +
                 raw_chunks_.size() * kChunkStates * words_ * sizeof(uint64_t) +
                 key_chunks_.size() * kChunkStates * blocks_ * sizeof(uint32_t);
  for (const BlockTable& t : block_tables_) {
    bytes += t.values.capacity() * sizeof(uint64_t) + t.ids.MemoryBytes();
  }
  return bytes;
}

}  // namespace symbolizer::search
