// Seeded generators of planning instances as PDDL problem text, for tests and bench_search:
// random Blocksworld (random initial towers, random goal towers with every block in the goal)
// in the style of PDDLGym's blocks.pddl (robot object, "action literal" facts in :init) or of
// blocks_operator_actions.pddl (0-ary hand predicates), and Towers of Hanoi from peg1 to peg3
// in the style of hanoi.pddl (with (move ?disc ?to) literals) or hanoi_operator_actions.pddl.
// The same arguments always give the same text (SplitMix64 of core/util/rng.h, no std
// distributions).
#ifndef SYMBOLIZER_SIM_GENERATORS_INSTANCE_GENERATORS_H_
#define SYMBOLIZER_SIM_GENERATORS_INSTANCE_GENERATORS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace symbolizer::sim {

enum class BlocksStyle {
  kPddlGym,          // blocks.pddl: typed robot, (handempty robot), action literals
  kOperatorActions,  // blocks_operator_actions.pddl / blocks_medium.pddl: (handempty)
};

enum class HanoiStyle {
  kPddlGym,          // hanoi.pddl: (move ?disc ?to) literals in :init
  kOperatorActions,  // hanoi_operator_actions.pddl: no literals
};

// Towers as lists of block names, bottom first.
using Towers = std::vector<std::vector<std::string>>;

// A deterministic split of blocks b0..b{n-1} into random towers.
Towers RandomTowers(int num_blocks, uint64_t seed);

// INVALID_ARGUMENT for num_blocks outside [1, 1000].
absl::StatusOr<std::string> GenerateBlocksProblem(int num_blocks, uint64_t seed,
                                                  BlocksStyle style = BlocksStyle::kPddlGym);
// Blocks problem text for given towers (all blocks named in `init` must appear in `goal`).
std::string BlocksProblemText(const std::string& name, const Towers& init, const Towers& goal,
                              BlocksStyle style);

// INVALID_ARGUMENT for num_disks outside [1, 64].
absl::StatusOr<std::string> GenerateHanoiProblem(int num_disks,
                                                 HanoiStyle style = HanoiStyle::kPddlGym);

}  // namespace symbolizer::sim

#endif  // SYMBOLIZER_SIM_GENERATORS_INSTANCE_GENERATORS_H_
