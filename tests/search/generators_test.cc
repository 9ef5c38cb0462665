// The instance generators: every generated problem parses and grounds with the PDDLGym domain
// it targets, has the promised shape (towers, every block in the goal; disks on peg1 with the
// goal on peg3), is deterministic for a seed, and is solvable with the known optimum on small
// sizes (Hanoi: 2^n - 1 moves).
#include <set>

#include "core/search/search.h"
#include "gtest/gtest.h"
#include "sim/generators/instance_generators.h"
#include "tests/search/pddl_fixture.h"
#include "tests/testing/test_files.h"

namespace symbolizer::sim {
namespace {

using testing_search::CompileText;
using testing_search::Pddlgym;
using testing_search::ValidatesByReplay;
using testing_search::WorldSuccessors;

int Count(const std::vector<Atom>& atoms, const std::string& pred) {
  int n = 0;
  for (const Atom& a : atoms) n += a.predicate == pred;
  return n;
}

TEST(RandomTowers, PartitionOfAllBlocksDeterministic) {
  for (int n : {1, 2, 7, 40}) {
    Towers t = RandomTowers(n, 5);
    std::set<std::string> seen;
    for (const auto& tower : t) {
      EXPECT_FALSE(tower.empty());
      for (const auto& b : tower) EXPECT_TRUE(seen.insert(b).second) << b;
    }
    EXPECT_EQ(static_cast<int>(seen.size()), n);
    EXPECT_EQ(RandomTowers(n, 5), t);
  }
  EXPECT_NE(RandomTowers(20, 1), RandomTowers(20, 2));
}

TEST(BlocksGenerator, BothStylesParseWithTheirDomainAndHaveTheRightShape) {
  const std::string gym_domain = ReadTestFile(Pddlgym("blocks.pddl"));
  const std::string op_domain = ReadTestFile(Pddlgym("blocks_operator_actions.pddl"));
  ASSERT_FALSE(gym_domain.empty());
  for (int n : {1, 4, 10, 40}) {
    for (BlocksStyle style : {BlocksStyle::kPddlGym, BlocksStyle::kOperatorActions}) {
      absl::StatusOr<std::string> text = GenerateBlocksProblem(n, 3, style);
      ASSERT_TRUE(text.ok()) << text.status();
      EXPECT_EQ(*text, *GenerateBlocksProblem(n, 3, style));
      auto task = CompileText(style == BlocksStyle::kPddlGym ? gym_domain : op_domain, *text);
      ASSERT_TRUE(task.ok()) << task.status() << "\n" << *text;
      const TaskInfo& info = (*task)->info();
      const std::vector<Atom> init = info.AtomsOf(info.initial.view());
      // Every block is on the table or on exactly one block; towers have one clear top.
      EXPECT_EQ(Count(init, "ontable") + Count(init, "on"), n);
      EXPECT_EQ(Count(init, "clear"), Count(init, "ontable"));
      EXPECT_EQ(Count(init, "handempty"), 1);
      // Every block in the goal: on or ontable for each.
      const std::vector<Atom> goal = info.GoalAtoms();
      EXPECT_EQ(static_cast<int>(goal.size()), n);
      std::set<std::string> goal_blocks;
      for (const Atom& g : goal) goal_blocks.insert(g.args[0]);
      EXPECT_EQ(static_cast<int>(goal_blocks.size()), n);
      if (style == BlocksStyle::kPddlGym) {
        EXPECT_EQ(Count(init, "pickup"), n);
        EXPECT_EQ(Count(init, "stack"), n * (n - 1));
      } else {
        EXPECT_EQ(Count(init, "stack"), 0);
      }
    }
  }
  EXPECT_NE(*GenerateBlocksProblem(10, 1), *GenerateBlocksProblem(10, 2));
  EXPECT_EQ(GenerateBlocksProblem(0, 1).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(GenerateBlocksProblem(1001, 1).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(BlocksGenerator, SmallInstancesSolveOptimallyAndValidate) {
  const std::string domain = ReadTestFile(Pddlgym("blocks.pddl"));
  for (uint64_t seed = 0; seed < 4; ++seed) {
    auto task = CompileText(domain, *GenerateBlocksProblem(5, seed));
    ASSERT_TRUE(task.ok()) << task.status();
    WorldSuccessors a(*task), b(*task);
    auto bfs = RunSearch("bfs", {}, (*task)->info(), a, {});
    auto astar = RunSearch("astar", {{"heuristic", "blind"}}, (*task)->info(), b, {});
    ASSERT_TRUE(bfs.ok() && astar.ok());
    EXPECT_EQ(bfs->outcome, SearchOutcome::kSolved);
    EXPECT_EQ(bfs->plan.size(), astar->plan.size());
    EXPECT_TRUE(ValidatesByReplay(**task, bfs->plan));
    EXPECT_TRUE(ValidatesByReplay(**task, astar->plan));
  }
}

// 24 PDDLGym blocks: 16+-word states, which the engines store interned (block ids instead of
// bits). Runs are the same run to run, with batches of 1 and 16; bfws solves it, and every plan
// found replays.
TEST(BlocksGenerator, LargeStatesInternedSolveAndRepeat) {
  auto task = CompileText(ReadTestFile(Pddlgym("blocks.pddl")),
                          *GenerateBlocksProblem(24, 1, BlocksStyle::kPddlGym));
  ASSERT_TRUE(task.ok()) << task.status();
  ASSERT_GE((*task)->info().words_per_state(), 16u);
  for (const std::string engine : {"bfws", "gbfs-novelty", "siw", "bfs"}) {
    for (size_t batch : {1u, 16u}) {
      SearchControl control;
      control.budget.max_expansions = 10'000;
      WorldSuccessors a(*task, batch), b(*task, batch);
      auto r1 = RunSearch(engine, {}, (*task)->info(), a, control);
      auto r2 = RunSearch(engine, {}, (*task)->info(), b, control);
      ASSERT_TRUE(r1.ok() && r2.ok()) << engine;
      EXPECT_EQ(r1->plan, r2->plan) << engine;
      EXPECT_EQ(r1->stats.expanded, r2->stats.expanded) << engine;
      EXPECT_EQ(r1->stats.generated, r2->stats.generated) << engine;
      if (engine == "bfws") {
        ASSERT_EQ(r1->outcome, SearchOutcome::kSolved) << "batch " << batch;
      }
      if (r1->outcome != SearchOutcome::kSolved) continue;
      EXPECT_TRUE(ValidatesByReplay(**task, r1->plan)) << engine;
    }
  }
}

TEST(HanoiGenerator, ParsesAndHasOptimalLengthTwoToTheNMinusOne) {
  const std::string gym_domain = ReadTestFile(Pddlgym("hanoi.pddl"));
  const std::string op_domain = ReadTestFile(Pddlgym("hanoi_operator_actions.pddl"));
  for (int n = 1; n <= 6; ++n) {
    for (HanoiStyle style : {HanoiStyle::kPddlGym, HanoiStyle::kOperatorActions}) {
      absl::StatusOr<std::string> text = GenerateHanoiProblem(n, style);
      ASSERT_TRUE(text.ok());
      auto task = CompileText(style == HanoiStyle::kPddlGym ? gym_domain : op_domain, *text);
      ASSERT_TRUE(task.ok()) << task.status() << "\n" << *text;
      const TaskInfo& info = (*task)->info();
      EXPECT_EQ(static_cast<int>(info.goal.size()), n);
      const std::vector<Atom> init = info.AtomsOf(info.initial.view());
      EXPECT_EQ(Count(init, "smaller"), 3 * n + n * (n - 1) / 2);
      EXPECT_EQ(Count(init, "move"), style == HanoiStyle::kPddlGym ? n * (n + 2) : 0);
      WorldSuccessors succ(*task);
      auto r = RunSearch("bfs", {}, info, succ, {});
      ASSERT_TRUE(r.ok());
      EXPECT_EQ(r->outcome, SearchOutcome::kSolved);
      EXPECT_EQ(r->plan.size(), (size_t{1} << n) - 1) << n;
      EXPECT_TRUE(ValidatesByReplay(**task, r->plan));
    }
  }
  // The 3-disk instance matches PDDLGym's own hanoi problem0 up to formatting: same facts.
  auto ours = CompileText(gym_domain, *GenerateHanoiProblem(3));
  auto theirs = CompileText(gym_domain, ReadTestFile(Pddlgym("hanoi/problem0.pddl")));
  ASSERT_TRUE(ours.ok() && theirs.ok());
  auto sorted = [](std::vector<Atom> v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  EXPECT_EQ(sorted((*ours)->info().AtomsOf((*ours)->info().initial.view())),
            sorted((*theirs)->info().AtomsOf((*theirs)->info().initial.view())));
  EXPECT_EQ(sorted((*ours)->info().GoalAtoms()), sorted((*theirs)->info().GoalAtoms()));
  EXPECT_EQ(GenerateHanoiProblem(0).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace symbolizer::sim
