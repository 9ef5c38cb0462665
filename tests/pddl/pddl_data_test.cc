// Every PDDL file of the development data parses and grounds; BFS over PddlTask::Expand solves
// the ProDG, PDDLGym train and ViPlan simple problems.
#include <algorithm>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

#include "core/pddl/pddl.h"
#include "gtest/gtest.h"
#include "sim/pddl/pddl_world.h"
#include "tests/pddl/test_util.h"

namespace symbolizer::pddl {
namespace {

namespace fs = std::filesystem;
using testing::Bfs;
using testing::ReadFileOrDie;
using testing::SharedData;

struct Pair {
  std::string domain;
  std::string problem;
};

std::vector<std::string> PddlFilesIn(const std::string& dir, bool recursive) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  if (recursive) {
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      if (e.is_regular_file() && e.path().extension() == ".pddl") out.push_back(e.path());
    }
  } else {
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.is_regular_file() && e.path().extension() == ".pddl") out.push_back(e.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Pair> PairsOf(const std::string& domain, const std::string& dir, bool recursive) {
  std::vector<Pair> out;
  for (const std::string& p : PddlFilesIn(dir, recursive)) out.push_back({domain, p});
  return out;
}

std::shared_ptr<const sim::PddlTask> CompileOrFail(const Pair& p) {
  TaskSpec spec{"pddl", ReadFileOrDie(p.domain), ReadFileOrDie(p.problem), ""};
  auto task = sim::PddlTask::Compile(spec, p.domain, p.problem);
  EXPECT_TRUE(task.ok()) << p.problem << ": " << task.status();
  return task.ok() ? *task : nullptr;
}

std::vector<Pair> ProdgPairs() {
  std::vector<Pair> out;
  for (const char* d : {"blocksworld", "cooking", "hanoi"}) {
    std::string base = SharedData(std::string("prodg/") + d);
    auto v = PairsOf(base + "/domain.pddl", base + "/problems", false);
    out.insert(out.end(), v.begin(), v.end());
  }
  return out;
}

std::vector<Pair> PddlgymTrainPairs() {
  std::vector<Pair> out;
  for (const char* n : {"blocks", "blocks_operator_actions", "hanoi", "hanoi_operator_actions"}) {
    std::string base = SharedData(std::string("pddlgym/") + n);
    auto v = PairsOf(base + ".pddl", base, false);
    out.insert(out.end(), v.begin(), v.end());
  }
  auto v = PairsOf(SharedData("pddlgym/blocks_operator_actions.pddl"),
                   SharedData("pddlgym/blocks_subgoal_problems_train"), false);
  out.insert(out.end(), v.begin(), v.end());
  return out;
}

TEST(PddlDataTest, ProdgAndPddlgymProblemsSolveByBfs) {
  std::vector<Pair> pairs = ProdgPairs();
  std::vector<Pair> gym = PddlgymTrainPairs();
  pairs.insert(pairs.end(), gym.begin(), gym.end());
  ASSERT_GE(pairs.size(), 21u + 21u);
  for (const Pair& p : pairs) {
    auto task = CompileOrFail(p);
    if (task == nullptr) continue;
    auto plan = Bfs(*task);
    ASSERT_TRUE(plan.has_value()) << p.problem;
    EXPECT_GT(plan->size(), 0u) << p.problem;
  }
}

TEST(PddlDataTest, BlocksMediumCompiles) {
  auto pairs = PairsOf(SharedData("pddlgym/blocks_medium.pddl"), SharedData("pddlgym/blocks_medium"),
                       false);
  ASSERT_EQ(pairs.size(), 40u);
  for (const Pair& p : pairs) {
    auto task = CompileOrFail(p);
    if (task == nullptr) continue;
    EXPECT_GT(task->info().actions.size(), 0u);
    EXPECT_FALSE(task->ApplicableActions(task->info().initial.view()).empty());
  }
}

TEST(PddlDataTest, ViplanSimpleBfsLengths) {
  std::string base = SharedData("viplan/blocksworld");
  auto pairs = PairsOf(base + "/domain.pddl", base + "/problems/simple", false);
  ASSERT_EQ(pairs.size(), 25u);
  std::vector<size_t> lengths;
  for (const Pair& p : pairs) {
    auto task = CompileOrFail(p);
    ASSERT_NE(task, nullptr);
    auto plan = Bfs(*task);
    ASSERT_TRUE(plan.has_value()) << p.problem;
    lengths.push_back(plan->size());
  }
  EXPECT_EQ(*std::min_element(lengths.begin(), lengths.end()), 3u);
  EXPECT_EQ(*std::max_element(lengths.begin(), lengths.end()), 5u);
  double mean = std::accumulate(lengths.begin(), lengths.end(), 0.0) / lengths.size();
  EXPECT_NEAR(mean, 3.64, 1e-9);
}

TEST(PddlDataTest, ViplanOtherProblemsCompile) {
  std::string base = SharedData("viplan/blocksworld");
  std::vector<Pair> pairs = PairsOf(base + "/domain.pddl", base + "/problems", true);
  auto extra = PairsOf(base + "/domain.pddl", base + "/extra", false);
  pairs.insert(pairs.end(), extra.begin(), extra.end());
  ASSERT_GE(pairs.size(), 25u + 10u + 1u + 3u);
  for (const Pair& p : pairs) CompileOrFail(p);
}

TEST(PddlDataTest, HouseholdTasksParseAndGround) {
  std::string base = SharedData("viplan/household");
  auto pairs = PairsOf(base + "/domain.pddl", base + "/simple", false);
  ASSERT_EQ(pairs.size(), 5u);
  for (const Pair& p : pairs) {
    auto task = CompileOrFail(p);
    if (task == nullptr) continue;
    EXPECT_FALSE(task->info().actions.empty()) << p.problem;
    EXPECT_FALSE(task->info().goal.empty()) << p.problem;
  }
}

}  // namespace
}  // namespace symbolizer::pddl
