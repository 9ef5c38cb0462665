// The one successor interface every search engine uses: a batch of states in, their legal
// actions and successor states out. The planner knows the world only through it (no action
// model). Implementations: in-process (sim/world/local_successor_generator.h, straight to a
// compiled world task) and remote (client/, the simulator service's Expand RPC, fanned out to
// replicas).
#ifndef SYMBOLIZER_CORE_SUCCESSOR_SUCCESSOR_GENERATOR_H_
#define SYMBOLIZER_CORE_SUCCESSOR_SUCCESSOR_GENERATOR_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/types/span.h"
#include "core/task/state.h"

namespace symbolizer {

// What one Expand call may hold. Worlds check it before they allocate a parent's successors, so
// a batch that would take gigabytes (a wide action's quadratic successors) stops with
// RESOURCE_EXHAUSTED at the first parent over it, not after it has been built. The defaults
// bound a search's batch in the planner (in-process, or a replica's reply as it is unpacked)
// far above what a search's batch of real tasks holds (1,024 states of 100 blocks: 128 MB); the
// simulator service gives each reply its own, smaller budget (--max_expand_reply_bytes).
struct ExpandBudget {
  size_t max_successors = 4'000'000;
  size_t max_bytes = size_t{512} << 20;  // the successors' bits and snapshots
};

// Successors of a batch of parents, stored flat so that a million successors cost a handful of
// allocations. Successors of parent i are [begin[i], begin[i+1]), in ascending action id, and
// every implementation must produce the same bytes for the same input (determinism).
struct ExpandResult {
  size_t words_per_state = 0;
  std::vector<uint32_t> begin{0};      // size num_parents()+1
  std::vector<ActionId> action;        // per successor
  std::vector<uint64_t> bits;          // per successor, words_per_state words
  std::vector<std::string> snapshots;  // per successor; empty vector when the world has none
  ExpandBudget budget;                 // kept by Clear
  // Which bound a failed Reserve hit.
  enum class Exhausted { kNone, kSuccessors, kBytes } exhausted = Exhausted::kNone;

  void Clear(size_t words) {
    words_per_state = words;
    begin.assign(1, 0);
    action.clear();
    bits.clear();
    snapshots.clear();
    snapshot_bytes_ = 0;
    exhausted = Exhausted::kNone;
  }
  // Bytes the successors hold: their bits and snapshots.
  size_t bytes() const { return bits.size() * sizeof(uint64_t) + snapshot_bytes_; }
  // OK when `count` more successors, with `snapshot_bytes` of snapshots in all, fit the budget;
  // otherwise RESOURCE_EXHAUSTED (and `exhausted` says which bound). Call it before allocating.
  absl::Status Reserve(size_t count, size_t snapshot_bytes = 0) {
    const size_t successors = action.size() + count;
    if (successors > budget.max_successors) {
      exhausted = Exhausted::kSuccessors;
      return absl::ResourceExhaustedError(absl::StrCat("expanding needs ", successors,
                                                       " successors, over the budget of ",
                                                       budget.max_successors));
    }
    const size_t need = bytes() + count * words_per_state * sizeof(uint64_t) + snapshot_bytes;
    if (need > budget.max_bytes) {
      exhausted = Exhausted::kBytes;
      return absl::ResourceExhaustedError(
          absl::StrCat("expanding needs ", need, " bytes, over the budget of ", budget.max_bytes));
    }
    return absl::OkStatus();
  }
  size_t num_parents() const { return begin.size() - 1; }
  size_t num_successors() const { return action.size(); }
  StateView successor(size_t j) const {
    return StateView{absl::Span<const uint64_t>(bits.data() + j * words_per_state, words_per_state),
                     snapshots.empty() ? absl::string_view() : absl::string_view(snapshots[j])};
  }
  // Appends one successor of the parent being filled; call EndParent() after each parent.
  void Add(ActionId a, absl::Span<const uint64_t> state_bits, std::string snapshot = {}) {
    action.push_back(a);
    bits.insert(bits.end(), state_bits.begin(), state_bits.end());
    snapshot_bytes_ += snapshot.size();
    if (!snapshot.empty() || !snapshots.empty()) {
      snapshots.resize(action.size() - 1);
      snapshots.push_back(std::move(snapshot));
    }
  }
  void EndParent() {
    if (!snapshots.empty()) snapshots.resize(action.size());
    begin.push_back(static_cast<uint32_t>(action.size()));
  }
  // Adds snapshots placed in `snapshots` directly (merging replies) to bytes().
  void CountSnapshotBytes(size_t n) { snapshot_bytes_ += n; }

 private:
  size_t snapshot_bytes_ = 0;
};

class SuccessorGenerator {
 public:
  virtual ~SuccessorGenerator() = default;
  // Fills `out` with the legal actions and successors of each state. Thread-compatible: one
  // search calls it from one thread at a time. UNAVAILABLE / DEADLINE_EXCEEDED for transport
  // failures of remote implementations; INVALID_ARGUMENT for a malformed state.
  virtual absl::Status Expand(absl::Span<const StateView> states, ExpandResult& out) = 0;
  // How many states a call should carry for best throughput (remote ones want big batches).
  virtual size_t preferred_batch() const { return 1; }
};

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_SUCCESSOR_SUCCESSOR_GENERATOR_H_
