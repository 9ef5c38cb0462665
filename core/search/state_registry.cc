#include "core/search/state_registry.h"

#include <sys/mman.h>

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

StateRegistry::StateRegistry(size_t words_per_state) : words_(words_per_state) {
  table_.assign(1024, 0);
  mask_ = table_.size() - 1;
}

StateId StateRegistry::Find(const uint64_t* bits, uint64_t hash) const {
  const uint64_t tag = hash & 0xffffffff00000000ull;
  for (size_t i = Index(tag);; i = (i + 1) & mask_) {
    const uint64_t slot = table_[i];
    if (slot == 0) return kNoState;
    if ((slot & 0xffffffff00000000ull) == tag) {
      const StateId id = static_cast<StateId>((slot & 0xffffffffull) - 1);
      if (std::memcmp(this->bits(id), bits, words_ * sizeof(uint64_t)) == 0) return id;
    }
  }
}

StateId StateRegistry::Insert(const uint64_t* bits, uint64_t hash) {
  // Keep the load factor at or below 1/2: probe chains stay short.
  if ((size_ + 1) * 2 > table_.size()) Grow();
  const StateId id = static_cast<StateId>(size_);
  if ((size_ & (kChunkStates - 1)) == 0) {
    chunks_.push_back(MakeArenaBlock<uint64_t>(kChunkStates * words_));
  }
  std::memcpy(chunks_.back().get() + (size_ & (kChunkStates - 1)) * words_, bits,
              words_ * sizeof(uint64_t));
  ++size_;
  size_t i = Index(hash);
  while (table_[i] != 0) i = (i + 1) & mask_;
  table_[i] = MakeSlot(id, hash);
  return id;
}

StateId StateRegistry::FindOrInsert(const uint64_t* bits, uint64_t hash, bool& inserted) {
  StateId id = Find(bits, hash);
  inserted = id == kNoState;
  if (inserted) id = Insert(bits, hash);
  return id;
}

void StateRegistry::Grow() {
  std::vector<uint64_t> old;
  old.swap(table_);
  table_.assign(old.size() * 2, 0);
  mask_ = table_.size() - 1;
  for (uint64_t slot : old) {
    if (slot == 0) continue;
    size_t i = Index(slot);
    while (table_[i] != 0) i = (i + 1) & mask_;
    table_[i] = slot;
  }
}

}  // namespace symbolizer::search
