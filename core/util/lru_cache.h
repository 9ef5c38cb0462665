// A map that keeps its `capacity` most recently used entries: the compiled-task caches of the
// simulator and of the simulator service. Not thread-safe; the owner locks.
#ifndef SYMBOLIZER_CORE_UTIL_LRU_CACHE_H_
#define SYMBOLIZER_CORE_UTIL_LRU_CACHE_H_

#include <cstddef>
#include <functional>
#include <iterator>
#include <list>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/hash/hash.h"

namespace symbolizer {

template <typename Key, typename Value, typename Hash = absl::Hash<Key>,
          typename Eq = std::equal_to<Key>>
class LruCache {
 public:
  // Capacity 0 keeps nothing.
  explicit LruCache(size_t capacity) : capacity_(capacity) {}
  LruCache(const LruCache&) = delete;
  LruCache& operator=(const LruCache&) = delete;

  // The value of `key`, now the most recently used; nullptr when absent.
  Value* Find(const Key& key) {
    auto it = index_.find(key);
    if (it == index_.end()) return nullptr;
    entries_.splice(entries_.begin(), entries_, it->second);
    return &it->second->second;
  }

  // The value of `key`, inserting `value` when absent (the least recently used entries beyond
  // the capacity are dropped); either way it is now the most recently used. nullptr when the
  // capacity is 0.
  Value* FindOrInsert(Key key, Value value) {
    if (Value* found = Find(key)) return found;
    if (capacity_ == 0) return nullptr;
    entries_.emplace_front(std::move(key), std::move(value));
    index_.emplace(KeyRef{&entries_.front().first}, entries_.begin());
    while (entries_.size() > capacity_) {
      index_.erase(KeyRef{&entries_.back().first});
      entries_.pop_back();
    }
    return &entries_.front().second;
  }

  size_t size() const { return entries_.size(); }

 private:
  using Entries = std::list<std::pair<const Key, Value>>;
  // The index points at the keys in `entries_` (list nodes do not move), so a key is stored
  // once however large it is.
  struct KeyRef {
    const Key* key;
  };
  struct RefHash {
    using is_transparent = void;
    size_t operator()(KeyRef r) const { return Hash{}(*r.key); }
    size_t operator()(const Key& k) const { return Hash{}(k); }
  };
  struct RefEq {
    using is_transparent = void;
    bool operator()(KeyRef a, KeyRef b) const { return Eq{}(*a.key, *b.key); }
    bool operator()(KeyRef a, const Key& b) const { return Eq{}(*a.key, b); }
    bool operator()(const Key& a, KeyRef b) const { return Eq{}(a, *b.key); }
  };

  const size_t capacity_;
  Entries entries_;  // most recently used first
  absl::flat_hash_map<KeyRef, typename Entries::iterator, RefHash, RefEq> index_;
};

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_UTIL_LRU_CACHE_H_
