// The default engine (`anytime`) through the PDDL world: on small generated and PDDLGym
// instances it solves, every plan replays, the plans it reports (and streams) get strictly
// shorter, the last one is the result, and "proven optimal" is claimed exactly when the length
// is the optimum (BFS's), which on Hanoi is 2^n - 1. Also: a budget that ends the improving
// keeps the best plan (SOLVED, not proven); the batch option gives one run whatever the
// generator's preferred batch; the paper engine's expansion counts are those it had before the
// anytime work.
#include <string>
#include <vector>

#include "core/search/search.h"
#include "gtest/gtest.h"
#include "sim/generators/instance_generators.h"
#include "tests/search/pddl_fixture.h"
#include "tests/testing/test_files.h"

namespace symbolizer {
namespace {

using testing_search::CompileText;
using testing_search::Pddlgym;
using testing_search::ValidatesByReplay;
using testing_search::WorldSuccessors;

struct Case {
  std::string name;
  std::shared_ptr<const sim::PddlTask> task;
};

std::vector<Case> SmallCases() {
  const std::string blocks = ReadTestFile(Pddlgym("blocks.pddl"));
  const std::string hanoi = ReadTestFile(Pddlgym("hanoi.pddl"));
  std::vector<std::pair<std::string, std::pair<std::string, std::string>>> texts;
  for (int n : {3, 4, 5, 6}) {
    texts.push_back({"hanoi-" + std::to_string(n), {hanoi, *sim::GenerateHanoiProblem(n)}});
  }
  for (uint64_t seed : {1, 2, 3}) {
    texts.push_back({"blocks-7-s" + std::to_string(seed),
                     {blocks, *sim::GenerateBlocksProblem(7, seed, sim::BlocksStyle::kPddlGym)}});
  }
  texts.push_back(
      {"pddlgym/blocks/problem9", {blocks, ReadTestFile(Pddlgym("blocks/problem9.pddl"))}});
  std::vector<Case> out;
  for (const auto& [name, text] : texts) {
    auto task = CompileText(text.first, text.second);
    EXPECT_TRUE(task.ok()) << name << ": " << task.status();
    if (task.ok()) out.push_back({name, *task});
  }
  return out;
}

size_t OptimalLength(const std::shared_ptr<const sim::PddlTask>& task) {
  WorldSuccessors succ(task);
  absl::StatusOr<SearchResult> r = RunSearch("bfs", {}, task->info(), succ, {});
  EXPECT_TRUE(r.ok() && r->outcome == SearchOutcome::kSolved);
  return r.ok() ? r->plan.size() : 0;
}

TEST(Anytime, IsTheDefault) { EXPECT_STREQ(kDefaultEngine, "anytime"); }

TEST(Anytime, SolvesImprovesStreamsAndFlagsTheOptimumCorrectly) {
  int proven = 0, improved = 0;
  for (const Case& c : SmallCases()) {
    SCOPED_TRACE(c.name);
    const TaskInfo& info = c.task->info();
    WorldSuccessors succ(c.task);
    std::vector<SearchProgress> announced;
    SearchControl control;
    control.budget.max_time = absl::Seconds(60);  // never reached: these end with a proof
    control.on_progress = [&](const SearchProgress& p) {
      if (!p.new_plan.empty()) announced.push_back(p);
    };
    absl::StatusOr<SearchResult> r = RunSearch(kDefaultEngine, {}, info, succ, control);
    ASSERT_TRUE(r.ok()) << r.status();
    ASSERT_EQ(r->outcome, SearchOutcome::kSolved);
    EXPECT_TRUE(ValidatesByReplay(*c.task, r->plan));

    // Strictly shorter plans, the last being the result; each was streamed with its actions.
    ASSERT_FALSE(r->improvements.empty());
    for (size_t i = 1; i < r->improvements.size(); ++i) {
      EXPECT_LT(r->improvements[i].length, r->improvements[i - 1].length);
      EXPECT_GE(r->improvements[i].expanded, r->improvements[i - 1].expanded);
    }
    EXPECT_EQ(r->improvements.back().length, static_cast<int>(r->plan.size()));
    improved += r->improvements.size() > 1;
    ASSERT_EQ(announced.size(), r->improvements.size());
    for (size_t i = 0; i < announced.size(); ++i) {
      EXPECT_EQ(announced[i].plans_found, static_cast<int>(i + 1));
      EXPECT_EQ(announced[i].best_plan_length, r->improvements[i].length);
      ASSERT_EQ(static_cast<int>(announced[i].new_plan.size()), r->improvements[i].length);
      std::vector<ActionId> ids;
      for (const GroundAction& a : announced[i].new_plan) ids.push_back(*info.FindAction(a));
      EXPECT_TRUE(ValidatesByReplay(*c.task, ids)) << "streamed plan " << i + 1;
    }

    // Small instances end with a proof, and the proof is right.
    const size_t optimum = OptimalLength(c.task);
    EXPECT_TRUE(r->proven_optimal);
    if (r->proven_optimal) {
      EXPECT_EQ(r->plan.size(), optimum);
    }
    proven += r->proven_optimal;
    if (c.name.rfind("hanoi-", 0) == 0) {
      EXPECT_EQ(r->plan.size(), (size_t{1} << info.goal.size()) - 1);
    }
  }
  EXPECT_GE(proven, 8);
  EXPECT_GE(improved, 1);  // bfws's first plan is not always the shortest
}

TEST(Anytime, ABudgetAfterTheFirstPlanKeepsItUnproven) {
  // 10 blocks: the first plan comes fast, the proof is far beyond a few thousand expansions.
  auto task = CompileText(ReadTestFile(Pddlgym("blocks.pddl")),
                          *sim::GenerateBlocksProblem(10, 1, sim::BlocksStyle::kPddlGym));
  ASSERT_TRUE(task.ok()) << task.status();
  WorldSuccessors first_run(*task);
  SearchControl control;
  control.budget.max_expansions = 20'000;
  absl::StatusOr<SearchResult> r = RunSearch("anytime", {}, (*task)->info(), first_run, control);
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->outcome, SearchOutcome::kSolved);
  EXPECT_EQ(r->stats.expanded, 20'000);  // the budget ended it, exactly
  EXPECT_FALSE(r->proven_optimal);
  EXPECT_TRUE(ValidatesByReplay(**task, r->plan));
  EXPECT_EQ(r->improvements.back().length, static_cast<int>(r->plan.size()));
  EXPECT_LT(r->improvements.front().expanded, 20'000);
}

TEST(BatchOption, OneRunWhateverTheGeneratorPrefers) {
  auto task = CompileText(ReadTestFile(Pddlgym("blocks.pddl")),
                          *sim::GenerateBlocksProblem(8, 2, sim::BlocksStyle::kPddlGym));
  ASSERT_TRUE(task.ok()) << task.status();
  for (const std::string engine : {"gbfs", "astar", "symbolizer", "bfws", "anytime"}) {
    SCOPED_TRACE(engine);
    std::vector<SearchResult> runs;
    for (size_t preferred : {1u, 7u, 64u}) {
      WorldSuccessors succ(*task, preferred);
      SearchControl control;
      control.budget.max_expansions = 100'000;
      absl::StatusOr<SearchResult> r =
          RunSearch(engine, {{"batch", "32"}}, (*task)->info(), succ, control);
      ASSERT_TRUE(r.ok()) << r.status();
      ASSERT_EQ(r->outcome, SearchOutcome::kSolved);
      EXPECT_TRUE(ValidatesByReplay(**task, r->plan));
      runs.push_back(*r);
    }
    for (const SearchResult& r : runs) {
      EXPECT_EQ(r.plan, runs[0].plan);
      EXPECT_EQ(r.stats.expanded, runs[0].stats.expanded);
      EXPECT_EQ(r.stats.generated, runs[0].stats.generated);
      EXPECT_EQ(r.stats.successor_calls, runs[0].stats.successor_calls);
    }
    // 32 states per call, except where a step had fewer open nodes.
    EXPECT_LT(runs[0].stats.successor_calls, runs[0].stats.expanded);
  }
}

TEST(PaperEngine, ExpansionCountsAreUnchanged) {
  // symbolizer, batch 1: expanded / generated / plan length as bench_search measured them at
  // commit 64f769f, before the anytime engine, the bound and the batch option existed.
  struct Pin {
    std::string name;
    std::string domain, problem;
    EngineOptions options;
    int64_t expanded, generated;
    size_t plan;
  };
  const std::string blocks = ReadTestFile(Pddlgym("blocks.pddl"));
  const std::string hanoi = ReadTestFile(Pddlgym("hanoi.pddl"));
  const std::string problem9 = ReadTestFile(Pddlgym("blocks/problem9.pddl"));
  const std::vector<Pin> pins = {
      {"pddlgym/blocks/problem9", blocks, problem9, {}, 4082, 12469, 19},
      {"pddlgym/blocks/problem9 g_ties=high",
       blocks,
       problem9,
       {{"g_ties", "high"}},
       2907,
       9188,
       19},
      {"gen-hanoi-7", hanoi, *sim::GenerateHanoiProblem(7), {}, 1876, 5627, 127},
      {"gen-blocks-10-s2 g_ties=high",
       blocks,
       *sim::GenerateBlocksProblem(10, 2, sim::BlocksStyle::kPddlGym),
       {{"g_ties", "high"}},
       50160,
       280658,
       18},
  };
  for (const Pin& p : pins) {
    SCOPED_TRACE(p.name);
    auto task = CompileText(p.domain, p.problem);
    ASSERT_TRUE(task.ok()) << task.status();
    WorldSuccessors succ(*task);
    absl::StatusOr<SearchResult> r = RunSearch("symbolizer", p.options, (*task)->info(), succ, {});
    ASSERT_TRUE(r.ok()) << r.status();
    EXPECT_EQ(r->outcome, SearchOutcome::kSolved);
    EXPECT_EQ(r->stats.expanded, p.expanded);
    EXPECT_EQ(r->stats.generated, p.generated);
    EXPECT_EQ(r->plan.size(), p.plan);
    EXPECT_TRUE(ValidatesByReplay(**task, r->plan));
  }
}

}  // namespace
}  // namespace symbolizer
