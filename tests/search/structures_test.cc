// The search data structures against brute force: novelty tables of width 1 and 2 (dense,
// hashed and saturated, with delta and full evaluation, with static atoms dropping out), the
// state registry, and the bucket open list's order.
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "core/search/novelty.h"
#include "core/search/open_list.h"
#include "core/search/state_registry.h"
#include "gtest/gtest.h"

namespace symbolizer::search {
namespace {

using Bits = std::vector<uint64_t>;

std::vector<uint32_t> TrueAtoms(const Bits& b) {
  std::vector<uint32_t> out;
  for (size_t w = 0; w < b.size(); ++w)
    for (uint64_t x = b[w]; x; x &= x - 1)
      out.push_back(static_cast<uint32_t>(w * 64 + __builtin_ctzll(x)));
  return out;
}

// The definition, with sets.
class BruteNovelty {
 public:
  explicit BruteNovelty(int width) : width_(width) {}
  int Rank(const Bits& s) const {
    std::vector<uint32_t> t = TrueAtoms(s);
    if (records_ == 0) return 1;
    for (uint32_t a : t)
      if (!atoms_.count(a)) return 1;
    if (width_ < 2) return 2;
    for (size_t i = 0; i < t.size(); ++i)
      for (size_t j = i + 1; j < t.size(); ++j)
        if (!pairs_.count({t[i], t[j]})) return 2;
    return 3;
  }
  void Record(const Bits& s) {
    std::vector<uint32_t> t = TrueAtoms(s);
    ++records_;
    for (uint32_t a : t) atoms_.insert(a);
    for (size_t i = 0; i < t.size(); ++i)
      for (size_t j = i + 1; j < t.size(); ++j) pairs_.insert({t[i], t[j]});
  }

 private:
  int width_;
  int records_ = 0;
  std::set<uint32_t> atoms_;
  std::set<std::pair<uint32_t, uint32_t>> pairs_;
};

struct Scenario {
  size_t atoms;
  int width;
  size_t cap_bytes;
  int steps;
  size_t num_static;            // atoms true in the root and (for the first half) in every state
  size_t max_hashed_pairs = 0;  // 0: derived from cap_bytes
};

// A random search-like walk: children of recorded states with a few flipped atoms; a block of
// "static" atoms is true everywhere except that, late on, some of them start to flip too.
void RunAgainstBruteForce(const Scenario& sc, uint32_t seed, bool expect_exact) {
  std::mt19937 rng(seed);
  const size_t words = (sc.atoms + 63) / 64;
  NoveltyTable table(sc.atoms, sc.width, sc.cap_bytes, sc.max_hashed_pairs);
  BruteNovelty brute(sc.width);
  const size_t num_static = sc.num_static;
  std::uniform_int_distribution<size_t> any_atom(0, sc.atoms - 1);
  std::uniform_int_distribution<size_t> dynamic_atom(num_static, sc.atoms - 1);
  Bits root(words, 0);
  for (size_t a = 0; a < num_static; ++a) root[a >> 6] |= uint64_t{1} << (a & 63);
  for (int k = 0; k < 6; ++k) {
    const size_t a = dynamic_atom(rng);
    root[a >> 6] |= uint64_t{1} << (a & 63);
  }
  std::vector<Bits> recorded = {root};
  table.Record(root.data(), nullptr);
  brute.Record(root);
  Bits fresh(words);
  int mismatches = 0, novel = 0;
  for (int step = 0; step < sc.steps; ++step) {
    const Bits& parent =
        recorded[std::uniform_int_distribution<size_t>(0, recorded.size() - 1)(rng)];
    Bits child = parent;
    const int flips = 1 + static_cast<int>(rng() % 3);
    for (int f = 0; f < flips; ++f) {
      const size_t a = step > sc.steps / 2 && rng() % 4 == 0 ? any_atom(rng) : dynamic_atom(rng);
      child[a >> 6] ^= uint64_t{1} << (a & 63);
    }
    FreshBits(child.data(), parent.data(), words, fresh.data());
    const int want = brute.Rank(child);
    const int delta = table.Evaluate(child.data(), fresh.data());
    const int full = table.Evaluate(child.data(), nullptr);
    if (expect_exact) {
      ASSERT_EQ(delta, want) << "step " << step;
      ASSERT_EQ(full, want) << "step " << step;
    } else {
      // A saturated table stops recording pairs, so it can only report more novelty than the
      // truth (a lower rank), never less: IW never prunes a novel state.
      ASSERT_LE(delta, want) << "step " << step;
      ASSERT_LE(full, want) << "step " << step;
    }
    mismatches += delta != want;
    // Record like IW (only novel states) most of the time, like BFWS (always) otherwise.
    if (want <= sc.width || rng() % 5 == 0) {
      novel += want <= sc.width;
      if (rng() % 2 == 0) {
        table.Record(child.data(), fresh.data());
      } else {
        table.Record(child.data(), nullptr);
      }
      brute.Record(child);
      recorded.push_back(child);
    }
  }
  EXPECT_GT(novel, 10);
  if (sc.width == 2) {
    EXPECT_EQ(table.dense(), sc.cap_bytes >= (1 << 20));
  }
  if (!expect_exact) {
    EXPECT_GT(mismatches, 0) << "the saturated case should differ somewhere";
  }
}

TEST(Novelty, WidthOneMatchesBruteForce) {
  RunAgainstBruteForce({150, 1, 1 << 20, 3000, 50}, 1, true);
  RunAgainstBruteForce({70, 1, 1 << 20, 3000, 20}, 2, true);
}

TEST(Novelty, WidthTwoDenseMatchesBruteForce) {
  for (uint32_t seed : {3u, 4u, 5u}) RunAgainstBruteForce({150, 2, 1 << 20, 3000, 50}, seed, true);
  RunAgainstBruteForce({64, 2, 1 << 20, 2000, 0}, 6, true);
}

TEST(Novelty, WidthTwoHashedFallbackMatchesBruteForce) {
  // A 1 KB cap forces the hash set early; give it room for all pairs (the exact check needs an
  // unsaturated table).
  RunAgainstBruteForce({3000, 2, 1 << 10, 400, 60, 1 << 20}, 7, true);
  RunAgainstBruteForce({300, 2, 1 << 10, 2000, 100, 1 << 20}, 8, true);
}

TEST(Novelty, SaturatedTableOnlyOverstatesNovelty) {
  RunAgainstBruteForce({600, 2, 2 << 10, 1500, 100}, 8, false);
  NoveltyTable t(600, 2, 2 << 10);
  std::mt19937 rng(9);
  Bits s(10, 0);
  t.Record(s.data(), nullptr);
  for (int i = 0; i < 300; ++i) {
    for (auto& w : s) w = rng() & rng();
    s[9] &= (uint64_t{1} << (600 - 576)) - 1;
    t.Record(s.data(), nullptr);
  }
  EXPECT_TRUE(t.saturated());
}

TEST(Novelty, RanksOnSmallHandExamples) {
  NoveltyTable t(8, 2, 1 << 10);
  Bits a{0b0011}, b{0b0101}, c{0b0110}, d{0b0111}, e{0b1000};
  EXPECT_EQ(t.Evaluate(a.data(), nullptr), 1);  // empty table
  t.Record(a.data(), nullptr);                  // atoms 0,1; pair (0,1)
  EXPECT_EQ(t.Evaluate(a.data(), nullptr), 3);
  EXPECT_EQ(t.Evaluate(b.data(), nullptr), 1);  // atom 2 new
  t.Record(b.data(), nullptr);                  // pairs (0,2)
  EXPECT_EQ(t.Evaluate(c.data(), nullptr), 2);  // pair (1,2) new
  t.Record(c.data(), nullptr);
  EXPECT_EQ(t.Evaluate(d.data(), nullptr), 3);  // (0,1),(0,2),(1,2) all seen
  EXPECT_EQ(t.Evaluate(e.data(), nullptr), 1);
  NoveltyTable w1(8, 1, 0);
  w1.Record(a.data(), nullptr);
  EXPECT_EQ(w1.Evaluate(c.data(), nullptr), 1);
  EXPECT_EQ(w1.Evaluate(a.data(), nullptr), 2);  // width 1: 2 means "not novel"
}

TEST(Novelty, PartitionsAreIndependent) {
  PartitionedNovelty p(16, 2, 4, 1 << 20);
  Bits a{0b1};
  p.table(2).Record(a.data(), nullptr);
  EXPECT_EQ(p.table(2).Evaluate(a.data(), nullptr), 3);
  EXPECT_EQ(p.table(1).Evaluate(a.data(), nullptr), 1);
  EXPECT_EQ(p.table(7).Evaluate(a.data(), nullptr), 1);  // grows past the initial count
  EXPECT_GT(p.MemoryBytes(), 0u);
}

TEST(StateRegistry, InsertFindAcrossGrowth) {
  std::mt19937_64 rng(11);
  const size_t words = 3;
  StateRegistry reg(words, StateStorage::kRaw);
  ASSERT_FALSE(reg.interned());
  std::vector<Bits> states;
  std::set<Bits> unique;
  for (int i = 0; i < 20000; ++i) {
    Bits s{rng() & 0xff, rng() & 0x3, rng() & 0x1f};  // many collisions in value space
    bool inserted = false;
    const StateId id = reg.FindOrInsert(s.data(), inserted);
    EXPECT_EQ(inserted, unique.insert(s).second);
    if (inserted) {
      EXPECT_EQ(id, states.size());
      states.push_back(s);
    } else {
      EXPECT_EQ(states[id], s);
    }
  }
  EXPECT_EQ(reg.size(), states.size());
  EXPECT_GT(reg.size(), 10000u);
  Bits out(words);
  for (size_t id = 0; id < states.size(); ++id) {
    ASSERT_EQ(reg.Find(states[id].data()), id);
    reg.Unpack(static_cast<StateId>(id), out.data());
    ASSERT_EQ(out, states[id]);
  }
  Bits absent{0x100, 0, 0};
  EXPECT_EQ(reg.Find(absent.data()), kNoState);
  // Bytes per state: the arena's words plus the table's slots, amortised.
  EXPECT_LT(static_cast<double>(reg.MemoryBytes()) / reg.size(), words * 8 * 2 + 8 * 4 + 1);
}

// Interned storage (forced), 10 words (two full blocks and a partial one): a search-like walk where
// each state is a stored state with a few bits flipped, found and inserted with and without that
// parent as the `similar` hint (the parent unpacked just before or not); every stored state
// unpacks to its bits; the static words make it much smaller than raw storage of the same states.
TEST(StateRegistry, InternedMatchesASetAndUnpacks) {
  const size_t words = 10;
  ASSERT_EQ(StateRegistry::StorageFor(53), StateStorage::kInterned);
  ASSERT_EQ(StateRegistry::StorageFor(12), StateStorage::kRaw);
  StateRegistry reg(words, StateStorage::kInterned);
  ASSERT_TRUE(reg.interned());
  std::mt19937_64 rng(12);
  StateRegistry raw(words, StateStorage::kRaw);
  Bits root(words, 0);
  for (size_t w = 1; w < words; ++w) root[w] = rng();  // only words 0, 4 and 9 ever change
  std::vector<Bits> states;
  std::map<Bits, StateId> ids;
  reg.Insert(root.data());
  raw.Insert(root.data());
  states.push_back(root);
  ids[root] = 0;
  for (int i = 0; i < 30000; ++i) {
    const StateId parent = static_cast<StateId>(rng() % states.size());
    Bits s = states[parent];
    for (int f = 0; f < 2; ++f) s[rng() % 2 == 0 ? 0 : 4] ^= uint64_t{1} << (rng() % 5);
    if (rng() % 50 == 0) s[words - 1] ^= 1;  // now and then the partial block changes too
    const StateId hint = rng() % 3 == 0 ? kNoState : parent;
    // Half the time the parent was just unpacked, as an engine does before expanding it: the
    // registry then compares with its cached bits instead of its block ids.
    if (rng() % 2 == 0) {
      Bits unpacked(words);
      reg.Unpack(parent, unpacked.data());
      ASSERT_EQ(unpacked, states[parent]);
    }
    if (rng() % 2 == 0) reg.Prefetch(s.data(), 1, hint);  // changes nothing a Find sees
    const StateId found = reg.Find(s.data(), hint);
    auto it = ids.find(s);
    if (it != ids.end()) {
      ASSERT_EQ(found, it->second) << "step " << i;
      continue;
    }
    ASSERT_EQ(found, kNoState) << "step " << i;
    // Insert sometimes straight after the Find (reusing its encoding), sometimes after an
    // unrelated Find (encoding again).
    StateId id;
    if (rng() % 4 == 0) {
      reg.Find(root.data());
      id = reg.Insert(s.data(), rng() % 2 == 0 ? hint : kNoState);
    } else {
      id = reg.InsertMissed();
    }
    ASSERT_EQ(id, states.size());
    raw.Insert(s.data());
    states.push_back(s);
    ids[s] = id;
  }
  EXPECT_GT(states.size(), 1000u);
  Bits out(words);
  for (size_t id = 0; id < states.size(); ++id) {
    reg.Unpack(static_cast<StateId>(id), out.data());
    ASSERT_EQ(out, states[id]) << id;
    ASSERT_EQ(reg.Find(states[id].data()), id);
  }
  // 3 block ids of 4 bytes per state instead of 80 bytes of bits.
  EXPECT_LT(reg.MemoryBytes() * 3, raw.MemoryBytes());
}

// Words of static atoms are stored once: 10-word states whose words 1-3 and 5-8 are static and
// word 9 half static, in both storage forms. Every state found as a set finds it, unpacks to its
// full bits (static words included); the few that change a static atom are stored apart.
TEST(StateRegistry, LeavesOutWordsOfStaticAtoms) {
  const size_t words = 10;
  Bits mask(words, ~uint64_t{0});
  mask[0] = 0;
  mask[4] = 0;
  mask[9] = 0xffffffff00000000ull;
  std::mt19937_64 rng(13);
  Bits root(words);
  for (uint64_t& w : root) w = rng();
  for (StateStorage storage : {StateStorage::kRaw, StateStorage::kInterned}) {
    StateRegistry reg(words, storage, mask);
    StateRegistry all(words, storage);
    EXPECT_EQ(reg.stored_words(), 3u);
    EXPECT_EQ(reg.words_per_state(), words);
    std::vector<Bits> states;
    std::map<Bits, StateId> ids;
    for (int i = 0; i < 20000; ++i) {
      Bits s = states.empty() ? root : states[rng() % states.size()];
      for (size_t w : {0, 4, 9}) s[w] ^= (uint64_t{1} << (rng() % 8)) & ~mask[w];
      if (rng() % 300 == 0) s[2 + rng() % 2 * 5] ^= uint64_t{1} << (rng() % 64);  // a static atom
      bool inserted = false, inserted_all = false;
      reg.Prefetch(s.data(), 1);
      const StateId id = reg.FindOrInsert(s.data(), inserted);
      ASSERT_EQ(all.FindOrInsert(s.data(), inserted_all), id);
      const bool fresh = ids.emplace(s, static_cast<StateId>(states.size())).second;
      ASSERT_EQ(inserted, fresh) << i;
      ASSERT_EQ(id, ids[s]) << i;
      if (fresh) states.push_back(s);
    }
    ASSERT_GT(states.size(), 1000u);
    EXPECT_GT(reg.stored_apart(), 0u);  // the states that changed a static atom
    Bits out(words);
    for (size_t id = 0; id < states.size(); ++id) {
      reg.Unpack(static_cast<StateId>(id), out.data());
      ASSERT_EQ(out, states[id]) << id;
      ASSERT_EQ(reg.Find(states[id].data()), id);
    }
    // Raw: 3 words a state instead of 10. (Interned, the three varying words now share a block,
    // which has more distinct values than each had alone.)
    if (storage == StateStorage::kRaw) {
      EXPECT_LT(reg.MemoryBytes() * 2, all.MemoryBytes());
    }
  }
}

// Mutex groups packed: 3-word states whose atoms 0-99 form ten groups of ten (at most one atom
// each), 100-149 vary alone and 150-191 are static, so 2 words are stored instead of 3. A walk
// moves atoms within groups; now and then a state breaks a group or changes a static atom,
// which the registry stores apart. In both storage forms, through Find and FindPrefetched, with
// and without the parent as the hint: every state is found as a set finds it and unpacks to its
// bits.
TEST(StateRegistry, PacksMutexGroupsAndStoresTheRestApart) {
  const size_t words = 3;
  Bits mask(words, 0);
  for (size_t bit = 150; bit < 192; ++bit) mask[bit >> 6] |= uint64_t{1} << (bit & 63);
  std::vector<std::vector<AtomId>> groups(10);
  for (AtomId a = 0; a < 100; ++a) groups[a / 10].push_back(a);
  groups.push_back({150, 151});  // static: left out
  std::mt19937_64 rng(14);
  auto set = [](Bits& s, size_t bit, bool v) {
    if (v) {
      s[bit >> 6] |= uint64_t{1} << (bit & 63);
    } else {
      s[bit >> 6] &= ~(uint64_t{1} << (bit & 63));
    }
  };
  Bits root(words, 0);
  for (size_t g = 0; g < 10; ++g) set(root, g * 10 + rng() % 10, g % 3 != 0);
  for (size_t bit = 100; bit < 192; ++bit) set(root, bit, rng() % 2 == 0);
  for (StateStorage storage : {StateStorage::kRaw, StateStorage::kInterned}) {
    StateRegistry reg(words, storage, mask, groups);
    EXPECT_TRUE(reg.packed());
    EXPECT_EQ(reg.stored_words(), 2u);
    EXPECT_EQ(reg.interned(), storage == StateStorage::kInterned);
    std::vector<Bits> states{root};
    std::map<Bits, StateId> ids{{root, 0}};
    reg.Insert(root.data());
    size_t broken = 0;
    for (int i = 0; i < 20000; ++i) {
      const StateId parent = static_cast<StateId>(rng() % states.size());
      if (rng() % 2 == 0) {
        Bits unpacked(words);
        reg.Unpack(parent, unpacked.data());
        ASSERT_EQ(unpacked, states[parent]);
      }
      // Three successors of `parent`, prefetched together.
      Bits children(3 * words);
      for (size_t c = 0; c < 3; ++c) {
        Bits s = states[parent];
        const size_t g = rng() % 10;
        for (size_t a = g * 10; a < g * 10 + 10; ++a) set(s, a, false);
        if (rng() % 4 != 0) set(s, g * 10 + rng() % 10, true);
        set(s, 100 + rng() % 50, rng() % 2 == 0);
        if (rng() % 200 == 0) {
          set(s, g * 10 + rng() % 10, true);  // perhaps a second atom of g
          set(s, (g + 1) % 10 * 10 + rng() % 10, true);
        }
        if (rng() % 400 == 0) set(s, 150 + rng() % 42, rng() % 2 == 0);  // a static atom
        std::copy(s.begin(), s.end(), children.begin() + c * words);
      }
      const StateId hint = rng() % 3 == 0 ? kNoState : parent;
      const bool prefetched = rng() % 2 == 0;
      if (prefetched) reg.Prefetch(children.data(), 3, hint);
      for (size_t c = 0; c < 3; ++c) {
        const Bits s(children.begin() + c * words, children.begin() + (c + 1) * words);
        const StateId found = prefetched ? reg.FindPrefetched(c) : reg.Find(s.data(), hint);
        auto it = ids.find(s);
        if (it != ids.end()) {
          ASSERT_EQ(found, it->second) << "step " << i;
          continue;
        }
        ASSERT_EQ(found, kNoState) << "step " << i;
        const StateId id = reg.InsertMissed();
        ASSERT_EQ(id, states.size());
        states.push_back(s);
        ids[s] = id;
        for (size_t g = 0; g < 10; ++g) {
          size_t holding = 0;
          for (size_t a = g * 10; a < g * 10 + 10; ++a) holding += (s[a >> 6] >> (a & 63)) & 1;
          broken += holding > 1;
        }
      }
    }
    EXPECT_GT(states.size(), 1000u);
    EXPECT_GT(broken, 0u);
    EXPECT_GT(reg.stored_apart(), 0u);
    EXPECT_LT(reg.stored_apart(), states.size() / 20);
    Bits out(words);
    for (size_t id = 0; id < states.size(); ++id) {
      reg.Unpack(static_cast<StateId>(id), out.data());
      ASSERT_EQ(out, states[id]) << id;
      ASSERT_EQ(reg.Find(states[id].data()), id);
    }
  }
  // Groups that shrink nothing (a single atom; every bit varying, so one 2-atom group saves one
  // bit of 192): stored as words.
  StateRegistry unpacked(words, StateStorage::kRaw, {}, {{0}, {64, 65}});
  EXPECT_FALSE(unpacked.packed());
  EXPECT_EQ(unpacked.stored_words(), 3u);
}

TEST(OpenList, LowestKeyFirstFifoWithinKey) {
  BucketOpenList open;
  open.Push(PackKey(2, 0), {1, 0});
  open.Push(PackKey(1, 5), {2, 0});
  open.Push(PackKey(1, 5), {3, 0});
  open.Push(PackKey(1, 4), {4, 0});
  open.Push(PackKey(0, 9, 9), {5, 0});
  std::vector<StateId> order;
  BucketOpenList::Entry e;
  while (open.Pop(e)) order.push_back(e.id);
  EXPECT_EQ(order, (std::vector<StateId>{5, 4, 2, 3, 1}));
  EXPECT_TRUE(open.empty());
  // Long-lived buckets compact without losing order.
  for (StateId i = 0; i < 10000; ++i) open.Push(PackKey(1), {i, 0});
  for (StateId i = 0; i < 10000; ++i) {
    ASSERT_TRUE(open.Pop(e));
    ASSERT_EQ(e.id, i);
    if (i % 3 == 0) open.Push(PackKey(1), {100000 + i, 0});
  }
  EXPECT_EQ(open.size(), 3334u);
  // Entries keep g unless told not to, at half the bytes.
  BucketOpenList ids(/*keep_g=*/false);
  EXPECT_FALSE(ids.keeps_g());
  for (StateId i = 0; i < 3334; ++i) ids.Push(PackKey(i % 2), {i, 7});
  EXPECT_LT(ids.MemoryBytes(), open.MemoryBytes());
  open.Push(PackKey(0), {9, 7});
  ASSERT_TRUE(open.Pop(e));
  EXPECT_EQ(e.id, 9u);
  EXPECT_EQ(e.g, 7u);
  ASSERT_TRUE(ids.Pop(e));
  EXPECT_EQ(e.id, 0u);
  EXPECT_EQ(e.g, 0u);
  ASSERT_TRUE(ids.Pop(e));
  EXPECT_EQ(e.id, 2u);  // key 0 first, FIFO
}

}  // namespace
}  // namespace symbolizer::search
