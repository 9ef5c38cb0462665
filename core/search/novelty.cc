#include "core/search/novelty.h"

#include <algorithm>

namespace symbolizer::search {
namespace {

// Calls f(atom) for every set bit of (a & b & ~c) (null b / c: no constraint), ascending; stops
// early when f returns false. Returns false when stopped early.
template <typename F>
bool ForEachBit(const uint64_t* a, const uint64_t* b, const uint64_t* not_c, size_t words, F&& f) {
  for (size_t w = 0; w < words; ++w) {
    uint64_t word = a[w];
    if (b != nullptr) word &= b[w];
    if (not_c != nullptr) word &= ~not_c[w];
    for (; word != 0; word &= word - 1) {
      if (!f(static_cast<uint32_t>(w * 64 + __builtin_ctzll(word)))) return false;
    }
  }
  return true;
}

}  // namespace

NoveltyTable::NoveltyTable(size_t num_atoms, int max_width, size_t max_pair_bytes)
    : num_atoms_(num_atoms),
      words_((num_atoms + 63) / 64),
      max_width_(std::clamp(max_width, 1, 2)),
      seen1_(words_, 0),
      always_(words_, 0) {
  if (max_width_ >= 2) {
    const uint64_t n = num_atoms_;
    const uint64_t pair_words = (n * (n > 0 ? n - 1 : 0) / 2 + 63) / 64;
    if (pair_words * sizeof(uint64_t) <= max_pair_bytes) {
      pairs_.assign(pair_words, 0);
    } else {
      dense_ = false;
      // A flat_hash_set entry costs about 8 bytes plus control bytes and slack.
      max_hashed_pairs_ = max_pair_bytes / 20;
    }
  }
}

bool NoveltyTable::SeenPair(uint32_t a, uint32_t b) const {
  const uint64_t i = PairIndex(a, b);
  if (dense_) return (pairs_[i >> 6] >> (i & 63)) & 1;
  return hashed_pairs_.contains(i);
}

void NoveltyTable::SetPair(uint32_t a, uint32_t b) {
  const uint64_t i = PairIndex(a, b);
  if (dense_) {
    pairs_[i >> 6] |= uint64_t{1} << (i & 63);
    return;
  }
  if (hashed_pairs_.size() >= max_hashed_pairs_) {
    if (!hashed_pairs_.contains(i)) saturated_ = true;
    return;
  }
  hashed_pairs_.insert(i);
}

int NoveltyTable::Evaluate(const uint64_t* state, const uint64_t* fresh) const {
  if (recorded_ == 0) return 1;
  const uint64_t* f = fresh != nullptr ? fresh : state;
  const bool new_atom = !ForEachBit(state, f, nullptr, words_,
                                    [&](uint32_t a) { return SeenAtom(a); });
  if (new_atom) return 1;
  if (max_width_ < 2) return 2;
  // Every atom of the state is seen, so pairs with an "always" atom are seen too.
  const bool new_pair = !ForEachBit(state, f, always_.data(), words_, [&](uint32_t a) {
    return ForEachBit(state, nullptr, always_.data(), words_,
                      [&](uint32_t b) { return a == b || SeenPair(a, b); });
  });
  return new_pair ? 2 : 3;
}

void NoveltyTable::Record(const uint64_t* state, const uint64_t* fresh) {
  if (recorded_ == 0) {
    for (size_t w = 0; w < words_; ++w) always_[w] = state[w];
    ForEachBit(state, nullptr, nullptr, words_, [&](uint32_t a) {
      seen1_[a >> 6] |= uint64_t{1} << (a & 63);
      seen_list_.push_back(a);
      return true;
    });
    recorded_ = 1;
    return;
  }
  const uint64_t* f = fresh != nullptr ? fresh : state;
  if (max_width_ >= 2) {
    // Atoms that stop being "always" true: write out their implied pairs once.
    for (size_t w = 0; w < words_; ++w) {
      for (uint64_t dropped = always_[w] & ~state[w]; dropped != 0; dropped &= dropped - 1) {
        const uint32_t b = static_cast<uint32_t>(w * 64 + __builtin_ctzll(dropped));
        for (uint32_t a : seen_list_) {
          if (a != b) SetPair(a, b);
        }
      }
    }
  }
  for (size_t w = 0; w < words_; ++w) always_[w] &= state[w];
  ForEachBit(state, f, nullptr, words_, [&](uint32_t a) {
    if (!SeenAtom(a)) {
      seen1_[a >> 6] |= uint64_t{1} << (a & 63);
      seen_list_.push_back(a);
    }
    return true;
  });
  if (max_width_ >= 2) {
    ForEachBit(state, f, always_.data(), words_, [&](uint32_t a) {
      ForEachBit(state, nullptr, always_.data(), words_, [&](uint32_t b) {
        if (a != b) SetPair(a, b);
        return true;
      });
      return true;
    });
  }
  ++recorded_;
}

size_t NoveltyTable::MemoryBytes() const {
  return (seen1_.capacity() + always_.capacity() + pairs_.capacity()) * sizeof(uint64_t) +
         seen_list_.capacity() * sizeof(uint32_t) + hashed_pairs_.capacity() * 9;
}

PartitionedNovelty::PartitionedNovelty(size_t num_atoms, int max_width, size_t num_partitions,
                                       size_t max_bytes)
    : num_atoms_(num_atoms),
      max_width_(max_width),
      per_table_bytes_(max_bytes / std::max<size_t>(1, num_partitions)),
      tables_(num_partitions) {}

NoveltyTable& PartitionedNovelty::table(size_t partition) {
  if (partition >= tables_.size()) tables_.resize(partition + 1);
  if (tables_[partition] == nullptr) {
    tables_[partition] = std::make_unique<NoveltyTable>(num_atoms_, max_width_, per_table_bytes_);
  }
  return *tables_[partition];
}

size_t PartitionedNovelty::MemoryBytes() const {
  size_t bytes = tables_.capacity() * sizeof(void*);
  for (const auto& t : tables_) {
    if (t != nullptr) bytes += t->MemoryBytes() + sizeof(NoveltyTable);
  }
  return bytes;
}

}  // namespace symbolizer::search
