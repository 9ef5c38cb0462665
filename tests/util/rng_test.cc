#include "core/util/rng.h"

#include "gtest/gtest.h"

namespace symbolizer {
namespace {

// The reference outputs of SplitMix64 from state 0 (the generator's published test vector):
// instances generated from a seed depend on this exact sequence.
TEST(SplitMix64Test, MatchesTheReferenceSequence) {
  SplitMix64 rng(0);
  EXPECT_EQ(rng.Next(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(rng.Next(), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(rng.Next(), 0x06c45d188009454fULL);
}

TEST(SplitMix64Test, BelowAndUniformStayInRange) {
  SplitMix64 a(7), b(7);
  for (int i = 0; i < 1000; ++i) {
    const uint64_t n = 1 + static_cast<uint64_t>(i % 13);
    const uint64_t below = a.Below(n);
    EXPECT_LT(below, n);
    EXPECT_EQ(below, b.Next() % n);  // Below is Next() % n, which the generators rely on
    const double u = a.Uniform();
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
    b.Next();
  }
}

}  // namespace
}  // namespace symbolizer
