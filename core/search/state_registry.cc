#include "core/search/state_registry.h"

#include <sys/mman.h>

#include <algorithm>
#include <bit>
#include <cassert>
#include <cstdlib>

namespace symbolizer::search {
namespace {

// memcpy and memcmp for sizes that may be 0, where a pointer may be null (the states of a task
// without atoms have no words, and an empty vector's data() is null): the C functions require
// valid pointers even then.
void CopyBytes(void* out, const void* in, size_t n) {
  if (n != 0) std::memcpy(out, in, n);
}
bool SameBytes(const void* a, const void* b, size_t n) {
  return n == 0 || std::memcmp(a, b, n) == 0;
}

// Copies and compares of a few words, inlined: the library calls cost more than the work for
// the 2-5 words of a packed state.
void CopyWords(uint64_t* out, const uint64_t* in, size_t n) {
  switch (n) {
    case 0:
      return;
    case 1:
      std::memcpy(out, in, 8);
      return;
    case 2:
      std::memcpy(out, in, 16);
      return;
    case 3:
      std::memcpy(out, in, 24);
      return;
    case 4:
      std::memcpy(out, in, 32);
      return;
    case 5:
      std::memcpy(out, in, 40);
      return;
    case 6:
      std::memcpy(out, in, 48);
      return;
    default:
      std::memcpy(out, in, n * sizeof(uint64_t));
  }
}
// Whether the `bytes` bytes at `a` (a multiple of 4) equal the first bytes of the words `b`.
bool EqualBytes(const uint8_t* a, const uint64_t* b, size_t bytes) {
  if (bytes > 48) return std::memcmp(a, b, bytes) == 0;
  uint64_t diff = 0;
  size_t i = 0;
  for (; i + 8 <= bytes; i += 8) {
    uint64_t x;
    std::memcpy(&x, a + i, 8);
    diff |= x ^ b[i / 8];
  }
  if (i < bytes) {
    uint32_t x;
    std::memcpy(&x, a + i, 4);
    diff |= x ^ static_cast<uint32_t>(b[i / 8]);
  }
  return diff == 0;
}

}  // namespace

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
  size_ = num_slots;
}

void IdTable::Grow() {
  ArenaBlock<uint64_t> old = std::move(slots_);
  const size_t old_slots = size_;
  Allocate(old_slots + old_slots / 2);
  uint64_t* slots = slots_.get();
  for (size_t j = 0; j < old_slots; ++j) {
    const uint64_t slot = old.get()[j];
    if (slot == 0) continue;
    size_t i = Index(slot);
    while (slots[i] != 0) i = Next(i);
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
                             absl::Span<const uint64_t> static_mask,
                             absl::Span<const std::vector<AtomId>> groups)
    : state_words_(words_per_state) {
  std::fill(std::begin(recent_ids_), std::end(recent_ids_), kNoState);
  varying_.assign(words_per_state, ~uint64_t{0});
  if (!static_mask.empty()) {
    for (size_t w = 0; w < words_per_state; ++w) {
      varying_[w] = ~static_mask[w];
      if (varying_[w] != 0) stored_.push_back(static_cast<uint32_t>(w));
    }
    if (stored_.size() == words_per_state) stored_.clear();  // nothing to leave out
  }
  words_ = stored_.empty() ? words_per_state : stored_.size();
  if (!groups.empty()) Pack(groups, words_);
  if (storage == StateStorage::kAuto) storage = StorageFor(words_);
  if (raw_bytes_ == 0) raw_bytes_ = words_ * sizeof(uint64_t);
  raw_words_.assign(words_, 0);
  query_.assign(words_, 0);
  if (storage == StateStorage::kInterned && words_ > 0) {
    blocks_ = (words_ + kBlockWords - 1) / kBlockWords;
    block_tables_.resize(blocks_);
    key_.resize(blocks_);
    pending_.resize(blocks_);
    pending_hash_.resize(blocks_);
    recent_bits_.assign(kRecent * blocks_ * kBlockWords, 0);
  }
}

void StateRegistry::Pack(absl::Span<const std::vector<AtomId>> groups, size_t selected) {
  const size_t bits = state_words_ * 64;
  auto varying = [&](AtomId a) { return a < bits && ((varying_[a >> 6] >> (a & 63)) & 1) != 0; };
  // Fields: the groups (their varying atoms not in an earlier group, if two or more), then the
  // other varying bits alone.
  std::vector<char> grouped(bits, 0);
  std::vector<std::vector<AtomId>> fields;
  for (const std::vector<AtomId>& g : groups) {
    std::vector<AtomId> atoms;
    for (AtomId a : g) {
      if (varying(a) && !grouped[a]) atoms.push_back(a);
    }
    if (atoms.size() < 2) continue;
    for (AtomId a : atoms) grouped[a] = 1;
    fields.push_back(std::move(atoms));
  }
  if (fields.empty()) return;
  for (AtomId a = 0; a < bits; ++a) {
    if (varying(a) && !grouped[a]) fields.push_back({a});
  }
  // First fit, widest first, into 4-byte units (a field never straddles two; a 40-block state
  // takes 9 units, 36 bytes, where whole words would take 40).
  auto width = [](const std::vector<AtomId>& f) {
    return static_cast<uint8_t>(std::bit_width(f.size()));  // values 0 (none) to size
  };
  std::vector<size_t> order(fields.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t x, size_t y) { return width(fields[x]) > width(fields[y]); });
  std::vector<uint32_t> used;  // bits used per unit
  std::vector<Field> placed(fields.size());
  for (size_t i : order) {
    const uint8_t wd = width(fields[i]);
    size_t u = 0;
    while (u < used.size() && used[u] + wd > 32) ++u;
    if (u == used.size()) used.push_back(0);
    placed[i] =
        Field{static_cast<uint32_t>(u / 2), static_cast<uint8_t>(u % 2 * 32 + used[u]), wd, 0};
    used[u] += wd;
  }
  const size_t units = used.size();
  if (units * 4 >= selected * sizeof(uint64_t)) return;  // packing stores no fewer bytes
  codes_.assign(bits, AtomCode{});
  for (size_t i = 0; i < fields.size(); ++i) {
    Field f = placed[i];
    f.first = static_cast<uint32_t>(field_atoms_.size());
    for (size_t v = 0; v < fields[i].size(); ++v) {
      const AtomId a = fields[i][v];
      codes_[a] = AtomCode{f.word, f.shift, f.width, static_cast<uint32_t>(v + 1)};
      field_atoms_.push_back(a);
    }
    fields_.push_back(f);
  }
  words_ = (units + 1) / 2;
  raw_bytes_ = units * 4;
  stored_.clear();
  ref_bits_.assign(state_words_, 0);
  ref_stored_.assign(words_, 0);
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
  // A group the start breaks would send every state it reaches apart.
  std::vector<std::vector<AtomId>> groups;
  for (const std::vector<AtomId>& g : task.mutex_groups) {
    size_t holding = 0;
    for (AtomId a : g) holding += a < task.atoms.size() && task.initial.Has(a);
    if (holding <= 1) groups.push_back(g);
  }
  return StateRegistry(words, StateStorage::kAuto, mask, groups);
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
  if (blocks_ == 0) return EqualBytes(raw(id), query_.data(), raw_bytes_);
  return std::memcmp(key(id), key_.data(), blocks_ * sizeof(uint32_t)) == 0;
}

bool StateRegistry::StoredWords(const uint64_t* bits, StateId similar, uint64_t* out) const {
  if (packed()) {
    return similar != kNoState && LoadReference(similar) ? PackFromReference(bits, out)
                                                         : PackWhole(bits, out);
  }
  if (stored_.empty()) {
    CopyBytes(out, bits, words_ * sizeof(uint64_t));
    return true;
  }
  for (size_t i = 0; i < words_; ++i) out[i] = bits[stored_[i]];
  return UnstoredWordsMatch(bits);
}

bool StateRegistry::PackWhole(const uint64_t* bits, uint64_t* out) const {
  std::memset(out, 0, words_ * sizeof(uint64_t));
  for (size_t w = 0; w < state_words_; ++w) {
    if ((bits[w] & ~varying_[w]) != fixed_[w]) return false;
    for (uint64_t m = bits[w] & varying_[w]; m != 0; m &= m - 1) {
      if (!SetField(codes_[w * 64 + std::countr_zero(m)], out)) return false;  // a second atom
    }
  }
  return true;
}

// From the reference's packing: the fields of the atoms that stopped holding cleared, then those
// of the atoms that started holding set (an action moves an atom within a group).
bool StateRegistry::PackFromReference(const uint64_t* bits, uint64_t* out) const {
  const uint64_t* ref = ref_bits_.data();
  CopyWords(out, ref_stored_.data(), words_);
  constexpr size_t kMaxStarted = 32;  // more, and packing it whole is as cheap
  AtomId started[kMaxStarted];
  size_t num_started = 0;
  for (size_t w = 0; w < state_words_; ++w) {
    const uint64_t changed = bits[w] ^ ref[w];
    if (changed == 0) continue;
    if ((changed & ~varying_[w]) != 0) return false;
    for (uint64_t m = changed & ref[w]; m != 0; m &= m - 1) {
      const AtomCode& c = codes_[w * 64 + std::countr_zero(m)];
      out[c.word] &= ~(FieldMask(c.width) << c.shift);
    }
    for (uint64_t m = changed & bits[w]; m != 0; m &= m - 1) {
      if (num_started == kMaxStarted) return PackWhole(bits, out);
      started[num_started++] = static_cast<AtomId>(w * 64 + std::countr_zero(m));
    }
  }
  for (size_t i = 0; i < num_started; ++i) {
    if (!SetField(codes_[started[i]], out)) return false;  // a second atom
  }
  return true;
}

bool StateRegistry::LoadReference(StateId id) const {
  if (id == ref_id_) return true;
  if (ApartBits(id) != nullptr) return false;
  const uint64_t* stored = Stored(id);
  CopyBytes(ref_stored_.data(), stored, words_ * sizeof(uint64_t));
  Expand(stored, ref_bits_.data());
  ref_id_ = id;
  return true;
}

void StateRegistry::FixStatics(const uint64_t* bits) {
  fixed_.resize(state_words_);
  for (size_t w = 0; w < state_words_; ++w) fixed_[w] = bits[w] & ~varying_[w];
}

StateId StateRegistry::Find(const uint64_t* bits, StateId similar) {
  if (size_ == 0) FixStatics(bits);
  query_similar_ = similar;
  query_apart_ = false;
  if (!StoredWords(bits, similar, query_.data())) return FindApart(bits);
  query_hash_ = HashBits(query_.data(), words_);
  table_.Prefetch(query_hash_);
  return Lookup();
}

StateId StateRegistry::FindPrefetched(size_t i) {
  query_similar_ = prefetched_similar_;
  query_apart_ = false;
  if (!prefetched_fits_[i]) return FindApart(prefetched_states_ + i * state_words_);
  CopyWords(query_.data(), prefetched_.data() + i * words_, words_);
  query_hash_ = prefetched_hash_[i];
  return Lookup();
}

StateId StateRegistry::Lookup() {
  if (blocks_ != 0) {
    encoded_ = 0;
    if (!Encode(query_similar_, false)) {
      query_missed_ = true;
      return kNoState;
    }
  }
  const StateId id = table_.Find(query_hash_, [&](StateId id) { return Equal(id); });
  query_missed_ = id == kNoState;
  return id;
}

StateId StateRegistry::FindApart(const uint64_t* bits) {
  if (apart_ == nullptr) apart_ = std::make_unique<Apart>();
  Apart& a = *apart_;
  const size_t bytes = state_words_ * sizeof(uint64_t);
  a.query.assign(bits, bits + state_words_);
  a.query_hash = HashBits(bits, state_words_);
  const StateId i = a.table.Find(a.query_hash, [&](StateId i) {
    return SameBytes(a.bits.data() + size_t{i} * state_words_, bits, bytes);
  });
  query_apart_ = true;
  query_missed_ = i == kNoState;
  return i == kNoState ? kNoState : a.ids[i];
}

void StateRegistry::Prefetch(const uint64_t* states, size_t count, StateId similar) {
  if (size_ == 0 && count > 0) FixStatics(states);
  prefetched_states_ = states;
  prefetched_similar_ = similar;
  prefetched_.resize(count * words_);
  prefetched_fits_.resize(count);
  prefetched_hash_.resize(count);
  // Blocks equal to the just-unpacked parent's are not looked up; the others are.
  const uint64_t* like_bits = blocks_ != 0 && similar != kNoState ? RecentBits(similar) : nullptr;
  uint64_t pad[kBlockWords];
  for (size_t s = 0; s < count; ++s) {
    const uint64_t* bits = states + s * state_words_;
    uint64_t* stored = prefetched_.data() + s * words_;
    prefetched_fits_[s] = StoredWords(bits, similar, stored);
    if (!prefetched_fits_[s]) continue;
    prefetched_hash_[s] = HashBits(stored, words_);
    table_.Prefetch(prefetched_hash_[s]);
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
  if (query_apart_) {
    // Whole, beside the others; its slot in the storage below holds zeros no Find compares.
    Apart& a = *apart_;
    a.ids.push_back(id);
    a.bits.insert(a.bits.end(), a.query.begin(), a.query.end());
    a.table.Insert(a.query_hash, static_cast<StateId>(a.ids.size() - 1), a.ids.size());
    std::fill(query_.begin(), query_.end(), 0);
    encoded_ = 0;
    query_similar_ = kNoState;
  }
  if (blocks_ == 0) {
    const size_t slot = size_ & (kRawChunkStates - 1);
    if (slot == 0) {
      raw_chunks_.push_back(
          MakeArenaBlock<uint64_t>(RawChunkWords(), /*huge_pages=*/!raw_chunks_.empty()));
    }
    CopyBytes(raw(id), query_.data(), raw_bytes_);
  } else {
    Encode(query_similar_, true);
    if (size_ == 0) key_chunks_.push_back(MakeArenaBlock<uint32_t>(kFirstKeyStates * blocks_));
    if (size_ >= kFirstKeyStates && ((size_ - kFirstKeyStates) & (kKeyChunkStates - 1)) == 0) {
      key_chunks_.push_back(MakeArenaBlock<uint32_t>(kKeyChunkStates * blocks_));
    }
    std::memcpy(KeySlot(id), key_.data(), blocks_ * sizeof(uint32_t));
  }
  ++size_;
  if (!query_apart_) table_.Insert(query_hash_, id, size_);
  query_apart_ = false;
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
  if (packed()) {
    std::memcpy(out, fixed_.data(), state_words_ * sizeof(uint64_t));
    for (const Field& f : fields_) {
      const uint64_t v = (stored[f.word] >> f.shift) & FieldMask(f.width);
      if (v == 0) continue;
      const AtomId a = field_atoms_[f.first + v - 1];
      out[a >> 6] |= uint64_t{1} << (a & 63);
    }
    return;
  }
  if (stored_.empty()) {
    std::memcpy(out, stored, words_ * sizeof(uint64_t));
    return;
  }
  std::memcpy(out, fixed_.data(), state_words_ * sizeof(uint64_t));
  for (size_t i = 0; i < words_; ++i) out[stored_[i]] = stored[i];
}

const uint64_t* StateRegistry::Stored(StateId id) const {
  if (blocks_ == 0) {
    if (raw_bytes_ % 8 == 0) return reinterpret_cast<const uint64_t*>(raw(id));
    raw_words_[words_ - 1] = 0;
    std::memcpy(raw_words_.data(), raw(id), raw_bytes_);
    return raw_words_.data();
  }
  const uint32_t* k = key(id);
  uint64_t* recent = recent_bits_.data() + recent_next_ * blocks_ * kBlockWords;
  recent_ids_[recent_next_] = id;
  recent_next_ = (recent_next_ + 1) % kRecent;
  for (size_t p = 0; p < blocks_; ++p) {
    std::memcpy(recent + p * kBlockWords, block_tables_[p].value(k[p]),
                kBlockWords * sizeof(uint64_t));
  }
  return recent;
}

const uint64_t* StateRegistry::ApartBits(StateId id) const {
  if (apart_ == nullptr) return nullptr;
  auto it = std::lower_bound(apart_->ids.begin(), apart_->ids.end(), id);
  if (it == apart_->ids.end() || *it != id) return nullptr;
  return apart_->bits.data() + size_t(it - apart_->ids.begin()) * state_words_;
}

void StateRegistry::Unpack(StateId id, uint64_t* out) const {
  if (const uint64_t* bits = ApartBits(id)) {
    std::memcpy(out, bits, state_words_ * sizeof(uint64_t));
    return;
  }
  if (packed()) {
    // Its successors are packed from it next.
    LoadReference(id);
    std::memcpy(out, ref_bits_.data(), state_words_ * sizeof(uint64_t));
    return;
  }
  Expand(Stored(id), out);
}

size_t StateRegistry::MemoryBytes() const {
  const size_t key_states =
      key_chunks_.empty() ? 0 : kFirstKeyStates + (key_chunks_.size() - 1) * kKeyChunkStates;
  size_t bytes = table_.MemoryBytes() + raw_chunks_.size() * RawChunkWords() * sizeof(uint64_t) +
                 key_states * blocks_ * sizeof(uint32_t);
  for (const BlockTable& t : block_tables_) bytes += t.MemoryBytes();
  if (apart_ != nullptr) {
    bytes += apart_->ids.capacity() * sizeof(StateId) + apart_->bits.capacity() * sizeof(uint64_t) +
             apart_->table.MemoryBytes();
  }
  // The packing's codes: 12 bytes a state bit, a search's fixed cost.
  bytes += codes_.capacity() * sizeof(AtomCode) + fields_.capacity() * sizeof(Field) +
           field_atoms_.capacity() * sizeof(AtomId);
  return bytes;
}

}  // namespace symbolizer::search
