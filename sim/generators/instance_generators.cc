#include "sim/generators/instance_generators.h"

#include "absl/strings/str_cat.h"
#include "core/util/rng.h"

namespace symbolizer::sim {
namespace {

// A gap between two neighbours of the shuffled order starts a new tower with this chance.
constexpr uint64_t kCutPercent = 30;

}  // namespace

Towers RandomTowers(int num_blocks, uint64_t seed) {
  SplitMix64 rng(seed);
  std::vector<std::string> order;
  for (int i = 0; i < num_blocks; ++i) order.push_back(absl::StrCat("b", i));
  for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.Below(i)]);
  Towers towers;
  for (size_t i = 0; i < order.size(); ++i) {
    if (i == 0 || rng.Below(100) < kCutPercent) towers.emplace_back();
    towers.back().push_back(order[i]);
  }
  return towers;
}

std::string BlocksProblemText(const std::string& name, const Towers& init, const Towers& goal,
                              BlocksStyle style) {
  const bool gym = style == BlocksStyle::kPddlGym;
  std::vector<std::string> blocks;
  for (const auto& t : init) blocks.insert(blocks.end(), t.begin(), t.end());
  std::string out =
      absl::StrCat("(define (problem ", name, ")\n    (:domain blocks)\n    (:objects\n");
  for (const std::string& b : blocks) absl::StrAppend(&out, "        ", b, " - block\n");
  if (gym) absl::StrAppend(&out, "        robot - robot\n");
  absl::StrAppend(&out, "    )\n    (:init\n");
  for (const auto& t : init) {
    absl::StrAppend(&out, "        (ontable ", t.front(), ")\n");
    for (size_t i = 1; i < t.size(); ++i)
      absl::StrAppend(&out, "        (on ", t[i], " ", t[i - 1], ")\n");
    absl::StrAppend(&out, "        (clear ", t.back(), ")\n");
  }
  absl::StrAppend(&out, gym ? "        (handempty robot)\n" : "        (handempty)\n");
  if (gym) {
    absl::StrAppend(&out, "\n        ; action literals\n");
    for (const std::string& x : blocks) {
      absl::StrAppend(&out, "        (pickup ", x, ")\n        (putdown ", x,
                      ")\n        (unstack ", x, ")\n");
      for (const std::string& y : blocks) {
        if (y != x) absl::StrAppend(&out, "        (stack ", x, " ", y, ")\n");
      }
    }
  }
  absl::StrAppend(&out, "    )\n    (:goal (and\n");
  for (const auto& t : goal) {
    for (size_t i = t.size(); i-- > 1;)
      absl::StrAppend(&out, "        (on ", t[i], " ", t[i - 1], ")\n");
    absl::StrAppend(&out, "        (ontable ", t.front(), ")\n");
  }
  absl::StrAppend(&out, "    ))\n)\n");
  return out;
}

absl::StatusOr<std::string> GenerateBlocksProblem(int num_blocks, uint64_t seed,
                                                  BlocksStyle style) {
  if (num_blocks < 1 || num_blocks > 1000) {
    return absl::InvalidArgumentError(
        absl::StrCat("blocks: num_blocks must be in [1, 1000], got ", num_blocks));
  }
  // Independent streams for the initial and the goal towers.
  const Towers init = RandomTowers(num_blocks, seed * 2 + 1);
  const Towers goal = RandomTowers(num_blocks, seed * 2 + 2);
  return BlocksProblemText(absl::StrCat("blocks-", num_blocks, "-", seed), init, goal, style);
}

absl::StatusOr<std::string> GenerateHanoiProblem(int num_disks, HanoiStyle style) {
  if (num_disks < 1 || num_disks > 64) {
    return absl::InvalidArgumentError(
        absl::StrCat("hanoi: num_disks must be in [1, 64], got ", num_disks));
  }
  const int n = num_disks;
  std::vector<std::string> pegs = {"peg1", "peg2", "peg3"}, disks;
  for (int i = 1; i <= n; ++i) disks.push_back(absl::StrCat("d", i));
  std::string out = absl::StrCat("(define (problem hanoi-", n, ")\n  (:domain hanoi)\n  (:objects");
  for (const auto& p : pegs) absl::StrAppend(&out, " ", p);
  for (const auto& d : disks) absl::StrAppend(&out, " ", d);
  absl::StrAppend(&out, ")\n  (:init\n");
  // (smaller ?x ?y): y is smaller than x. Every peg is "larger" than every disk; d1 is smallest.
  for (const auto& p : pegs) {
    for (const auto& d : disks) absl::StrAppend(&out, "   (smaller ", p, " ", d, ")\n");
  }
  for (int big = 2; big <= n; ++big) {
    for (int small = 1; small < big; ++small)
      absl::StrAppend(&out, "   (smaller d", big, " d", small, ")\n");
  }
  absl::StrAppend(&out, "   (clear peg2) (clear peg3) (clear d1)\n");
  absl::StrAppend(&out, "   (on d", n, " peg1)");
  for (int i = n - 1; i >= 1; --i) absl::StrAppend(&out, " (on d", i, " d", i + 1, ")");
  absl::StrAppend(&out, "\n");
  if (style == HanoiStyle::kPddlGym) {
    std::vector<std::string> all = disks;
    all.insert(all.end(), pegs.begin(), pegs.end());
    for (const auto& d : disks) {
      for (const auto& to : all) {
        if (to != d) absl::StrAppend(&out, "   (move ", d, " ", to, ")\n");
      }
    }
  }
  absl::StrAppend(&out, "  )\n  (:goal (and (on d", n, " peg3)");
  for (int i = n - 1; i >= 1; --i) absl::StrAppend(&out, " (on d", i, " d", i + 1, ")");
  absl::StrAppend(&out, "))\n  )\n");
  return out;
}

}  // namespace symbolizer::sim
