// Packed symbolic states. A state is one bit per atom of its task's atom space (TaskInfo::atoms)
// plus the world's opaque snapshot (physics poses; empty for purely symbolic worlds). Search
// stores only the bits; the snapshot rides along so any simulator replica can continue from it.
#ifndef SYMBOLIZER_CORE_TASK_STATE_H_
#define SYMBOLIZER_CORE_TASK_STATE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/strings/string_view.h"
#include "absl/types/span.h"

namespace symbolizer {

using AtomId = uint32_t;
using ActionId = uint32_t;

inline size_t WordsForAtoms(size_t num_atoms) { return (num_atoms + 63) / 64; }

// Whether `bits` holds exactly the words of `num_atoms` atoms with the last word's padding (the
// bits beyond the last atom) clear: a state with padding set is not a state of that task, and it
// would hash, compare and index (novelty tables are sized by the atoms) unlike the same state
// without it.
inline bool PaddingClear(absl::Span<const uint64_t> bits, size_t num_atoms) {
  if (bits.size() != WordsForAtoms(num_atoms)) return false;
  if (num_atoms % 64 == 0 || bits.empty()) return true;
  return (bits.back() & (~uint64_t{0} << (num_atoms % 64))) == 0;
}

inline bool TestBit(absl::Span<const uint64_t> bits, AtomId a) {
  return (bits[a >> 6] >> (a & 63)) & 1u;
}

// A borrowed view of a state.
struct StateView {
  absl::Span<const uint64_t> bits;
  absl::string_view snapshot;

  bool Has(AtomId a) const { return TestBit(bits, a); }
};

// An owned state.
struct State {
  std::vector<uint64_t> bits;
  std::string snapshot;

  State() = default;
  State(size_t num_atoms) : bits(WordsForAtoms(num_atoms), 0) {}
  State(std::vector<uint64_t> b, std::string s) : bits(std::move(b)), snapshot(std::move(s)) {}
  explicit State(StateView v) : bits(v.bits.begin(), v.bits.end()), snapshot(v.snapshot) {}

  bool Has(AtomId a) const { return TestBit(bits, a); }
  void Set(AtomId a, bool value = true) {
    if (value)
      bits[a >> 6] |= uint64_t{1} << (a & 63);
    else
      bits[a >> 6] &= ~(uint64_t{1} << (a & 63));
  }
  StateView view() const { return StateView{bits, snapshot}; }
  // Atom ids that hold, ascending.
  std::vector<AtomId> TrueAtoms() const;

  friend bool operator==(const State&, const State&) = default;
};

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_TASK_STATE_H_
