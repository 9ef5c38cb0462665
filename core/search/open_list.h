// The best-first engines' open list: FIFO buckets keyed by a packed lexicographic priority.
// Goal-count priorities take few distinct values, so an ordered map of buckets is cheap
// (log of the number of distinct keys) and ties are broken first-in first-out, like Fast
// Downward's bucket open lists, which keeps runs deterministic.
#ifndef SYMBOLIZER_CORE_SEARCH_OPEN_LIST_H_
#define SYMBOLIZER_CORE_SEARCH_OPEN_LIST_H_

#include <algorithm>
#include <cstdint>
#include <deque>
#include <map>

#include "core/search/state_registry.h"

namespace symbolizer::search {

// Packs up to three small non-negative components into one key ordered lexicographically
// (each clamped to 21 bits).
inline uint64_t PackKey(uint64_t a, uint64_t b = 0, uint64_t c = 0) {
  constexpr uint64_t kMax = (uint64_t{1} << 21) - 1;
  return (std::min(a, kMax) << 42) | (std::min(b, kMax) << 21) | std::min(c, kMax);
}

class BucketOpenList {
 public:
  struct Entry {
    StateId id;
    uint32_t g;  // g when pushed, to recognise stale entries after a reopening
  };

  // `keep_g`: entries keep their g (8 bytes an entry); without, Pop gives g = 0 (4 bytes: an
  // engine that never reopens, or whose reopened states always get a lower key, has no use for
  // it; about half of A*'s stored states sit in its open list).
  explicit BucketOpenList(bool keep_g = true) : keep_g_(keep_g) {}
  bool keeps_g() const { return keep_g_; }

  void Push(uint64_t key, Entry e) {
    std::deque<uint32_t>& q = buckets_[key];
    q.push_back(e.id);
    if (keep_g_) q.push_back(e.g);
    ++size_;
  }
  // The first entry of the lowest key; false when empty.
  bool Pop(Entry& e) {
    if (buckets_.empty()) return false;
    auto it = buckets_.begin();
    std::deque<uint32_t>& q = it->second;
    e.id = q.front();
    q.pop_front();
    e.g = 0;
    if (keep_g_) {
      e.g = q.front();
      q.pop_front();
    }
    --size_;
    if (q.empty()) buckets_.erase(it);
    return true;
  }
  bool empty() const { return size_ == 0; }
  size_t size() const { return size_; }
  size_t MemoryBytes() const {
    // A deque holds its entries in 512-byte blocks, plus a block map.
    return size_ * (keep_g_ ? 8 : 4) + buckets_.size() * (512 + 128);
  }

 private:
  // Deques grow in blocks without moving entries, and free them as they are popped.
  std::map<uint64_t, std::deque<uint32_t>> buckets_;
  size_t size_ = 0;
  bool keep_g_;
};

}  // namespace symbolizer::search

#endif  // SYMBOLIZER_CORE_SEARCH_OPEN_LIST_H_
