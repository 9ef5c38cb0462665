// PDDLGym's built-in domains for the sprite worlds (blocks.pddl, hanoi.pddl, embedded verbatim)
// and seeded generators of problems in PDDLGym's own form (robot object and "action literal"
// atoms such as (pickup a) or (move d1 peg2) in :init), used for the worlds' examples, the tests
// and bench_sim. Generators are pure functions of their arguments.
#ifndef SYMBOLIZER_SIM_SPRITE_PDDLGYM_PROBLEMS_H_
#define SYMBOLIZER_SIM_SPRITE_PDDLGYM_PROBLEMS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/strings/string_view.h"

namespace symbolizer::sim::sprite {

absl::string_view PddlgymBlocksDomain();
absl::string_view PddlgymHanoiDomain();

// "a", "b", ..., "z", "b26", "b27", ...
std::vector<std::string> LetterNames(int n);

// A Blocksworld problem over `blocks` for PDDLGym's blocks.pddl: the initial towers and the goal
// towers are random partitions drawn from `seed` (splitmix64, identical on every platform), the
// hand is empty, and every action literal is listed.
std::string BlocksProblem(const std::vector<std::string>& blocks, uint64_t seed,
                          absl::string_view problem_name);

// A Towers of Hanoi problem for PDDLGym's hanoi.pddl: every disc on pegs.front() (largest at
// the bottom), the goal the same tower on pegs.back(). `discs` is ordered smallest first.
std::string HanoiProblem(const std::vector<std::string>& pegs,
                         const std::vector<std::string>& discs, absl::string_view problem_name);

}  // namespace symbolizer::sim::sprite

#endif  // SYMBOLIZER_SIM_SPRITE_PDDLGYM_PROBLEMS_H_
