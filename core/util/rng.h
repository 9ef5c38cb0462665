// SplitMix64 (Steele, Lea and Flood, 2014): a tiny, fully specified pseudo-random generator. The
// worlds' instance generators, scene completion, the oracle's noise, the tests' random walks and
// the benchmarks draw from it, so a seed gives the same sequence with every compiler and standard
// library (std::mt19937 is specified, but std::uniform_*_distribution are not).
#ifndef SYMBOLIZER_CORE_UTIL_RNG_H_
#define SYMBOLIZER_CORE_UTIL_RNG_H_

#include <cstdint>

namespace symbolizer {

class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}

  uint64_t Next() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // Next() % n, n > 0: for the small n of shuffles and picks the modulo bias is negligible.
  uint64_t Below(uint64_t n) { return Next() % n; }
  // Uniform in [0, 1), from the top 53 bits.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

 private:
  uint64_t state_;
};

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_UTIL_RNG_H_
