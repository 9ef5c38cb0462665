// Every engine on the PDDLGym problems in the shared data, through the PDDL world: plans are
// validated by replay; bfs, blind A* and goal-count A* (admissible on these domains: one action
// achieves at most one goal atom) agree on the optimal length; Hanoi optima are 2^n - 1.
#include <filesystem>
#include <map>

#include "core/search/search.h"
#include "gtest/gtest.h"
#include "tests/search/pddl_fixture.h"
#include "tests/testing/test_files.h"

namespace symbolizer {
namespace {

using namespace testing_search;  // PDDLGym tasks, the in-process generator, replay checks

struct Problem {
  std::string name;
  std::string domain;
  std::string problem;
};

std::vector<Problem> Problems(const std::string& folder, const std::string& domain_file) {
  std::vector<Problem> out;
  const std::string dir = Pddlgym(folder);
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) {
    out.push_back({folder + "/" + std::filesystem::path(f).filename().string(),
                   ReadTestFile(Pddlgym(domain_file)), ReadTestFile(f)});
  }
  return out;
}

std::vector<Problem> SmallProblems() {
  std::vector<Problem> all;
  for (auto [folder, domain] : std::vector<std::pair<std::string, std::string>>{
           {"blocks", "blocks.pddl"},
           {"blocks_operator_actions", "blocks_operator_actions.pddl"},
           {"blocks_subgoal_problems_train", "blocks_operator_actions.pddl"},
           {"hanoi", "hanoi.pddl"},
           {"hanoi_operator_actions", "hanoi_operator_actions.pddl"}}) {
    std::vector<Problem> p = Problems(folder, domain);
    all.insert(all.end(), p.begin(), p.end());
  }
  return all;
}

TEST(PddlSearch, EveryEngineSolvesEverySmallPddlgymProblemWithValidPlans) {
  std::vector<Problem> problems = SmallProblems();
  ASSERT_GE(problems.size(), 20u);
  for (const Problem& p : problems) {
    auto task = CompileText(p.domain, p.problem);
    ASSERT_TRUE(task.ok()) << p.name << ": " << task.status();
    const TaskInfo& info = (*task)->info();
    std::map<std::string, size_t> length;
    for (const EngineInfo& e : ListEngines()) {
      for (size_t batch : {1u, 16u}) {
        WorldSuccessors succ(*task, batch);
        SearchControl control;
        control.budget.max_expansions = 2'000'000;
        auto r = RunSearch(e.name, {}, info, succ, control);
        ASSERT_TRUE(r.ok()) << p.name << " " << e.name << ": " << r.status();
        if (e.name == "iw1" || e.name == "iw2" || e.name == "siw") {
          // Incomplete by design (SIW can commit to a subgoal it cannot extend within width
          // 2); when they answer, the answer must be right.
          if (r->outcome != SearchOutcome::kSolved) {
            EXPECT_EQ(r->outcome, SearchOutcome::kIncomplete) << p.name << " " << e.name;
            continue;
          }
        }
        ASSERT_EQ(r->outcome, SearchOutcome::kSolved) << p.name << " " << e.name;
        EXPECT_TRUE(ValidatesByReplay(**task, r->plan)) << p.name << " " << e.name;
        if (batch == 1) length[e.name] = r->plan.size();
      }
    }
    WorldSuccessors succ(*task);
    auto blind = RunSearch("astar", {{"heuristic", "blind"}}, info, succ, {});
    ASSERT_TRUE(blind.ok());
    EXPECT_TRUE(ValidatesByReplay(**task, blind->plan));
    EXPECT_EQ(blind->plan.size(), length["bfs"]) << p.name;
    EXPECT_EQ(length["astar"], length["bfs"]) << p.name;
    for (const auto& [engine, len] : length)
      EXPECT_GE(len, length["bfs"]) << p.name << " " << engine;
    if (p.name.rfind("hanoi", 0) == 0) {
      const size_t disks = info.goal.size();
      EXPECT_EQ(length["bfs"], (size_t{1} << disks) - 1) << p.name;
    }
  }
}

TEST(PddlSearch, BfwsSolvesBlocksMedium) {
  // 40 problems of 10-29 blocks; BFWS solves them quickly.
  std::vector<Problem> problems = Problems("blocks_medium", "blocks_medium.pddl");
  ASSERT_EQ(problems.size(), 40u);
  int solved_bfws = 0;
  for (const Problem& p : problems) {
    auto task = CompileText(p.domain, p.problem);
    ASSERT_TRUE(task.ok()) << p.name << ": " << task.status();
    for (const std::string engine : {"bfws"}) {
      WorldSuccessors succ(*task);
      SearchControl control;
      control.budget.max_expansions = 200'000;
      auto r = RunSearch(engine, {}, (*task)->info(), succ, control);
      ASSERT_TRUE(r.ok()) << r.status();
      if (r->outcome == SearchOutcome::kSolved) {
        EXPECT_TRUE(ValidatesByReplay(**task, r->plan)) << p.name << " " << engine;
        solved_bfws += engine == "bfws";
      }
    }
  }
  EXPECT_EQ(solved_bfws, 40);
}

TEST(PddlSearch, SameResultRunToRun) {
  auto task = CompileText(ReadTestFile(Pddlgym("blocks.pddl")),
                          ReadTestFile(Pddlgym("blocks/problem9.pddl")));
  ASSERT_TRUE(task.ok());
  for (const EngineInfo& e : ListEngines()) {
    WorldSuccessors a(*task, 4), b(*task, 4);
    auto r1 = RunSearch(e.name, {}, (*task)->info(), a, {});
    auto r2 = RunSearch(e.name, {}, (*task)->info(), b, {});
    ASSERT_TRUE(r1.ok() && r2.ok());
    EXPECT_EQ(r1->outcome, r2->outcome) << e.name;
    EXPECT_EQ(r1->plan, r2->plan) << e.name;
    EXPECT_EQ(r1->stats.expanded, r2->stats.expanded) << e.name;
    EXPECT_EQ(r1->stats.generated, r2->stats.generated) << e.name;
  }
}

// The world's mutex groups only change how states are stored: every engine finds the same plan
// after the same expansions with them, without them, and with a false group added (two clear
// atoms: many reachable states break it, and the registry stores those apart), at batch 1 and
// 16, on every small PDDLGym problem.
TEST(PddlSearch, MutexGroupsChangeNoResult) {
  size_t broken_groups = 0;
  for (const Problem& p : SmallProblems()) {
    auto task = CompileText(p.domain, p.problem);
    ASSERT_TRUE(task.ok()) << p.name << ": " << task.status();
    const TaskInfo& info = (*task)->info();
    ASSERT_FALSE(info.mutex_groups.empty()) << p.name;
    TaskInfo none = info;
    none.mutex_groups.clear();
    TaskInfo lying = info;
    std::vector<AtomId> clear;
    for (AtomId a = 0; a < info.atoms.size(); ++a) {
      if (info.atoms[a].predicate == "clear" && clear.size() < 2) clear.push_back(a);
    }
    if (clear.size() == 2 && !(info.initial.Has(clear[0]) && info.initial.Has(clear[1]))) {
      for (std::vector<AtomId>& g : lying.mutex_groups)
        std::erase(g, clear[0]), std::erase(g, clear[1]);
      lying.mutex_groups.push_back(clear);
      ++broken_groups;
    }
    for (const char* engine : {"gbfs", "astar", "bfs", "bfws", "iw2", "symbolizer"}) {
      for (size_t batch : {1u, 16u}) {
        std::vector<SearchResult> results;
        for (const TaskInfo* t : std::vector<const TaskInfo*>{&info, &none, &lying}) {
          WorldSuccessors succ(*task, batch);
          SearchControl control;
          control.budget.max_expansions = 200'000;
          auto r = RunSearch(engine, {}, *t, succ, control);
          ASSERT_TRUE(r.ok()) << p.name << " " << engine << ": " << r.status();
          results.push_back(*std::move(r));
        }
        for (size_t k = 1; k < results.size(); ++k) {
          EXPECT_EQ(results[k].outcome, results[0].outcome) << p.name << " " << engine << " " << k;
          EXPECT_EQ(results[k].plan, results[0].plan) << p.name << " " << engine << " " << k;
          EXPECT_EQ(results[k].stats.expanded, results[0].stats.expanded)
              << p.name << " " << engine;
          EXPECT_EQ(results[k].stats.stored_states, results[0].stats.stored_states) << p.name;
        }
      }
    }
  }
  EXPECT_GT(broken_groups, 10u);
}

}  // namespace
}  // namespace symbolizer
