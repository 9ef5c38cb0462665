#include "core/util/lru_cache.h"

#include <string>

#include "gtest/gtest.h"

namespace symbolizer {
namespace {

TEST(LruCacheTest, KeepsTheMostRecentlyUsedAndDropsTheLeast) {
  LruCache<std::string, int> cache(2);
  EXPECT_EQ(*cache.FindOrInsert("a", 1), 1);
  EXPECT_EQ(*cache.FindOrInsert("b", 2), 2);
  ASSERT_NE(cache.Find("a"), nullptr);  // "a" is now the most recently used
  cache.FindOrInsert("c", 3);           // so "b" goes
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_EQ(cache.Find("b"), nullptr);
  EXPECT_EQ(*cache.Find("a"), 1);
  EXPECT_EQ(*cache.Find("c"), 3);
}

TEST(LruCacheTest, FindOrInsertKeepsTheStoredValueWhichCanBeReplaced) {
  LruCache<std::string, int> cache(2);
  cache.FindOrInsert("a", 1);
  int* a = cache.FindOrInsert("a", 7);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(*a, 1);
  *a = 8;
  EXPECT_EQ(*cache.Find("a"), 8);
  EXPECT_EQ(cache.size(), 1u);
}

TEST(LruCacheTest, ZeroCapacityKeepsNothing) {
  LruCache<int, int> cache(0);
  EXPECT_EQ(cache.FindOrInsert(1, 1), nullptr);
  EXPECT_EQ(cache.Find(1), nullptr);
  EXPECT_EQ(cache.size(), 0u);
}

// Keys whose hashes collide are still told apart by equality.
struct Colliding {
  size_t operator()(const std::string&) const { return 42; }
};

TEST(LruCacheTest, CollidingKeysStayApart) {
  LruCache<std::string, int, Colliding> cache(3);
  cache.FindOrInsert("x", 1);
  cache.FindOrInsert("y", 2);
  EXPECT_EQ(*cache.Find("x"), 1);
  EXPECT_EQ(*cache.Find("y"), 2);
  EXPECT_EQ(cache.Find("z"), nullptr);
}

}  // namespace
}  // namespace symbolizer
