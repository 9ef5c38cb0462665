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

NoveltyTable::NoveltyTable(size_t num_atoms, int max_width, size_t max_pair_bytes,
                           size_t max_hashed_pairs)
    : num_atoms_(num_atoms),
      words_((num_atoms + 63) / 64),
      max_width_(std::clamp(max_width, 1, 2)),
      max_pair_bytes_(max_pair_bytes),
      max_hashed_pairs_(max_hashed_pairs != 0 ? max_hashed_pairs : max_pair_bytes / 20),
      seen1_(words_, 0),
      always_(words_, 0) {
  if (max_width_ >= 2) compact_.assign(num_atoms_, kNoId);
}

uint32_t NoveltyTable::AssignCompact(uint32_t atom) {
  uint32_t& id = compact_[atom];
  if (id != kNoId) return id;
  id = num_compact_++;
  if (!dense_) return id;
  // Rows are widened by doubling (rarely), and each new row starts with its own bit set, so a
  // row check S & ~row(a) never reports the atom itself.
  size_t stride = std::max<size_t>(stride_, 1);
  while (stride * 64 < num_compact_) stride *= 2;
  const size_t need = size_t{num_compact_} * stride;
  if (need * sizeof(uint64_t) > max_pair_bytes_) {
    MoveToHashed();
    return id;
  }
  if (stride != stride_) {
    std::vector<uint64_t> wider(need, 0);
    for (uint32_t c = 0; c + 1 < num_compact_; ++c) {
      std::copy(Row(c), Row(c) + stride_, wider.data() + size_t{c} * stride);
    }
    pairs_.swap(wider);
    stride_ = stride;
  }
  if (need > pairs_.size()) pairs_.resize(std::max(need, pairs_.size() * 3 / 2), 0);
  Row(id)[id >> 6] |= uint64_t{1} << (id & 63);
  return id;
}

void NoveltyTable::MoveToHashed() {
  // Over the cap: move the pairs seen so far into a hash set and continue there.
  dense_ = false;
  for (uint32_t c = 0; c + 1 < num_compact_ && stride_ > 0; ++c) {
    const uint64_t* row = Row(c);
    for (size_t w = 0; w < stride_ && w * 64 < c; ++w) {
      uint64_t x = row[w];
      if ((w + 1) * 64 > c) x &= (uint64_t{1} << (c - w * 64)) - 1;  // the pairs (c, d < c)
      for (; x != 0; x &= x - 1) {
        if (hashed_pairs_.size() >= max_hashed_pairs_) {
          saturated_ = true;
          break;
        }
        hashed_pairs_.insert(PairIndex(c, static_cast<uint32_t>(w * 64 + __builtin_ctzll(x))));
      }
    }
  }
  std::vector<uint64_t>().swap(pairs_);
  stride_ = 0;
}

void NoveltyTable::SetHashedPair(uint64_t i) {
  if (hashed_pairs_.size() >= max_hashed_pairs_) {
    if (!hashed_pairs_.contains(i)) saturated_ = true;
    return;
  }
  hashed_pairs_.insert(i);
}

void NoveltyTable::LooseIds(const uint64_t* state, const uint64_t* mask,
                            std::vector<uint32_t>& out) const {
  out.clear();
  ForEachBit(state, mask, always_.data(), words_, [&](uint32_t a) {
    out.push_back(compact_[a]);
    return true;
  });
}

void NoveltyTable::IdBits(const std::vector<uint32_t>& ids, std::vector<uint64_t>& out) const {
  out.assign(stride_, 0);
  for (uint32_t c : ids) out[c >> 6] |= uint64_t{1} << (c & 63);
}

int NoveltyTable::Evaluate(const uint64_t* state, const uint64_t* fresh) const {
  if (recorded_ == 0) return 1;
  const uint64_t* f = fresh != nullptr ? fresh : state;
  // A new atom: word-wise, so the hundreds of static atoms of a full evaluation cost nothing.
  for (size_t w = 0; w < words_; ++w) {
    if ((state[w] & f[w] & ~seen1_[w]) != 0) return 1;
  }
  if (max_width_ < 2) return 2;
  // Every atom of the state is seen, so pairs with an "always" atom are seen too, and every
  // other atom has a compact id.
  LooseIds(state, nullptr, scratch_all_);
  const std::vector<uint32_t>& all = scratch_all_;
  if (fresh != nullptr) LooseIds(state, f, scratch_fresh_);
  const std::vector<uint32_t>& check = fresh != nullptr ? scratch_fresh_ : all;
  if (dense_) {
    IdBits(all, scratch_bits_);
    const uint64_t* s = scratch_bits_.data();
    for (uint32_t a : check) {
      const uint64_t* row = Row(a);
      for (size_t w = 0; w < stride_; ++w) {
        if ((s[w] & ~row[w]) != 0) return 2;
      }
    }
    return 3;
  }
  for (uint32_t a : check) {
    for (uint32_t b : all) {
      if (a != b && !hashed_pairs_.contains(PairIndex(a, b))) return 2;
    }
  }
  return 3;
}

void NoveltyTable::Record(const uint64_t* state, const uint64_t* fresh) {
  if (recorded_ == 0) {
    for (size_t w = 0; w < words_; ++w) {
      always_[w] = state[w];
      seen1_[w] = state[w];
    }
    recorded_ = 1;
    return;
  }
  const uint64_t* f = fresh != nullptr ? fresh : state;
  if (max_width_ >= 2) {
    // Atoms that stop being "always" true: they co-occurred with every atom seen so far, so
    // write those pairs out once (pairs with atoms still "always" stay implied).
    std::vector<uint32_t>& dropped = scratch_fresh_;
    dropped.clear();
    for (size_t w = 0; w < words_; ++w) {
      for (uint64_t x = always_[w] & ~state[w]; x != 0; x &= x - 1) {
        dropped.push_back(static_cast<uint32_t>(w * 64 + __builtin_ctzll(x)));
      }
    }
    if (!dropped.empty()) {
      for (size_t w = 0; w < words_; ++w) always_[w] &= state[w];
      for (uint32_t& b : dropped) b = AssignCompact(b);
      if (dense_) {
        // Rows of dropped atoms: every compact id; every row: the dropped atoms.
        IdBits(dropped, scratch_bits_);
        const size_t full_words = num_compact_ / 64, tail = num_compact_ % 64;
        for (uint32_t cb : dropped) {
          uint64_t* row = Row(cb);
          for (size_t w = 0; w < full_words; ++w) row[w] = ~uint64_t{0};
          if (tail != 0) row[full_words] |= (uint64_t{1} << tail) - 1;
        }
        for (uint32_t c = 0; c < num_compact_; ++c) {
          uint64_t* row = Row(c);
          for (size_t w = 0; w < stride_; ++w) row[w] |= scratch_bits_[w];
        }
      } else {
        for (uint32_t cb : dropped) {
          for (uint32_t c = 0; c < num_compact_; ++c) {
            if (c != cb) SetHashedPair(PairIndex(c, cb));
          }
        }
      }
    }
  } else {
    for (size_t w = 0; w < words_; ++w) always_[w] &= state[w];
  }
  for (size_t w = 0; w < words_; ++w) {
    for (uint64_t x = state[w] & f[w] & ~seen1_[w]; x != 0; x &= x - 1) {
      const uint32_t a = static_cast<uint32_t>(w * 64 + __builtin_ctzll(x));
      seen1_[w] |= uint64_t{1} << (a & 63);
      if (max_width_ >= 2) AssignCompact(a);
    }
  }
  if (max_width_ >= 2) {
    LooseIds(state, nullptr, scratch_all_);
    const std::vector<uint32_t>& all = scratch_all_;
    if (fresh != nullptr) LooseIds(state, f, scratch_fresh_);
    const std::vector<uint32_t>& add = fresh != nullptr ? scratch_fresh_ : all;
    if (dense_) {
      IdBits(all, scratch_bits_);
      for (uint32_t a : add) {
        uint64_t* row = Row(a);
        for (size_t w = 0; w < stride_; ++w) row[w] |= scratch_bits_[w];
      }
      if (fresh != nullptr) {
        // The other direction: every atom of the state has seen the fresh ones.
        for (uint32_t b : all) {
          uint64_t* row = Row(b);
          for (uint32_t a : add) row[a >> 6] |= uint64_t{1} << (a & 63);
        }
      }
    } else {
      for (uint32_t a : add) {
        for (uint32_t b : all) {
          if (a != b) SetHashedPair(PairIndex(a, b));
        }
      }
    }
  }
  ++recorded_;
}

size_t NoveltyTable::MemoryBytes() const {
  return (seen1_.capacity() + always_.capacity() + pairs_.capacity() + scratch_bits_.capacity()) *
             sizeof(uint64_t) +
         compact_.capacity() * sizeof(uint32_t) + hashed_pairs_.capacity() * 9;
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
