#include "sim/sprite/pddlgym_problems.h"

#include <vector>

#include "absl/strings/str_cat.h"
#include "core/util/rng.h"

namespace symbolizer::sim::sprite {
namespace {

// Random towers: a shuffled order, each block starting a new tower or going on top of the
// previous one with probability 1/2. Towers are listed bottom first.
std::vector<std::vector<std::string>> RandomTowers(const std::vector<std::string>& blocks,
                                                   SplitMix64& rng) {
  std::vector<std::string> order = blocks;
  for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.Below(i)]);
  std::vector<std::vector<std::string>> towers;
  for (const std::string& b : order) {
    if (towers.empty() || rng.Below(2) == 0) {
      towers.push_back({b});
    } else {
      towers.back().push_back(b);
    }
  }
  return towers;
}

}  // namespace

std::vector<std::string> LetterNames(int n) {
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i) {
    out.push_back(i < 26 ? std::string(1, static_cast<char>('a' + i)) : absl::StrCat("b", i));
  }
  return out;
}

std::string BlocksProblem(const std::vector<std::string>& blocks, uint64_t seed,
                          absl::string_view problem_name) {
  SplitMix64 rng(seed);
  const auto init_towers = RandomTowers(blocks, rng);
  auto goal_towers = RandomTowers(blocks, rng);
  std::string out =
      absl::StrCat("(define (problem ", problem_name, ")\n  (:domain blocks)\n  (:objects");
  for (const std::string& b : blocks) absl::StrAppend(&out, " ", b, " - block");
  absl::StrAppend(&out, " robot - robot)\n  (:init\n    (handempty robot)\n");
  for (const auto& t : init_towers) {
    absl::StrAppend(&out, "    (ontable ", t.front(), ")");
    for (size_t i = 1; i < t.size(); ++i) absl::StrAppend(&out, " (on ", t[i], " ", t[i - 1], ")");
    absl::StrAppend(&out, " (clear ", t.back(), ")\n");
  }
  for (const std::string& x : blocks) {
    absl::StrAppend(&out, "    (pickup ", x, ") (putdown ", x, ") (unstack ", x, ")");
    for (const std::string& y : blocks) {
      if (y != x) absl::StrAppend(&out, " (stack ", x, " ", y, ")");
    }
    absl::StrAppend(&out, "\n");
  }
  absl::StrAppend(&out, "  )\n  (:goal (and");
  for (const auto& t : goal_towers) {
    for (size_t i = 1; i < t.size(); ++i) absl::StrAppend(&out, " (on ", t[i], " ", t[i - 1], ")");
    if (t.size() == 1) absl::StrAppend(&out, " (ontable ", t.front(), ")");
  }
  absl::StrAppend(&out, "))\n)\n");
  return out;
}

std::string HanoiProblem(const std::vector<std::string>& pegs,
                         const std::vector<std::string>& discs, absl::string_view problem_name) {
  std::string out =
      absl::StrCat("(define (problem ", problem_name, ")\n  (:domain hanoi)\n  (:objects");
  for (const std::string& p : pegs) absl::StrAppend(&out, " ", p);
  for (const std::string& d : discs) absl::StrAppend(&out, " ", d);
  absl::StrAppend(&out, ")\n  (:init\n   ");
  for (const std::string& p : pegs) {
    for (const std::string& d : discs) absl::StrAppend(&out, " (smaller ", p, " ", d, ")");
  }
  absl::StrAppend(&out, "\n   ");
  for (size_t i = 0; i < discs.size(); ++i) {
    for (size_t j = 0; j < i; ++j)
      absl::StrAppend(&out, " (smaller ", discs[i], " ", discs[j], ")");
  }
  absl::StrAppend(&out, "\n   ");
  for (size_t k = 1; k < pegs.size(); ++k) absl::StrAppend(&out, " (clear ", pegs[k], ")");
  if (!discs.empty()) absl::StrAppend(&out, " (clear ", discs.front(), ")");
  auto tower = [&](const std::string& peg) {
    std::string s;
    for (size_t i = discs.size(); i-- > 0;) {
      absl::StrAppend(&s, " (on ", discs[i], " ", i + 1 == discs.size() ? peg : discs[i + 1], ")");
    }
    return s;
  };
  if (pegs.empty()) {
    absl::StrAppend(&out, ")\n  (:goal (and))\n)\n");
    return out;
  }
  absl::StrAppend(&out, "\n   ", tower(pegs.front()), "\n   ");
  for (const std::string& d : discs) {
    for (const std::string& to : pegs) absl::StrAppend(&out, " (move ", d, " ", to, ")");
    for (const std::string& to : discs) {
      if (to != d) absl::StrAppend(&out, " (move ", d, " ", to, ")");
    }
  }
  absl::StrAppend(&out, ")\n  (:goal (and", tower(pegs.back()), "))\n)\n");
  return out;
}

}  // namespace symbolizer::sim::sprite
