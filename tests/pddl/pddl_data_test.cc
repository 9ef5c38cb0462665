// Every PDDL file of the development data parses and grounds; BFS over PddlTask::Expand solves
// the ProDG, PDDLGym train and ViPlan simple problems.
#include <algorithm>
#include <filesystem>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"
#include "core/pddl/pddl.h"
#include "core/pddl/state_json.h"
#include "core/pddl/validate.h"
#include "core/pddl/writer.h"
#include "gtest/gtest.h"
#include "sim/pddl/pddl_world.h"
#include "tests/pddl/test_util.h"
#include "tests/testing/test_files.h"

namespace symbolizer::pddl {
namespace {

namespace fs = std::filesystem;
using testing::Bfs;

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
  TaskSpec spec{"pddl", ReadTestFile(p.domain), ReadTestFile(p.problem), ""};
  auto task = sim::PddlTask::Compile(spec, p.domain, p.problem);
  EXPECT_TRUE(task.ok()) << p.problem << ": " << task.status();
  return task.ok() ? *task : nullptr;
}

std::vector<Pair> ProdgPairs() {
  std::vector<Pair> out;
  for (const char* d : {"blocksworld", "cooking", "hanoi"}) {
    std::string base = SharedDataPath(std::string("prodg/") + d);
    auto v = PairsOf(base + "/domain.pddl", base + "/problems", false);
    out.insert(out.end(), v.begin(), v.end());
  }
  return out;
}

std::vector<Pair> PddlgymTrainPairs() {
  std::vector<Pair> out;
  for (const char* n : {"blocks", "blocks_operator_actions", "hanoi", "hanoi_operator_actions"}) {
    std::string base = SharedDataPath(std::string("pddlgym/") + n);
    auto v = PairsOf(base + ".pddl", base, false);
    out.insert(out.end(), v.begin(), v.end());
  }
  auto v = PairsOf(SharedDataPath("pddlgym/blocks_operator_actions.pddl"),
                   SharedDataPath("pddlgym/blocks_subgoal_problems_train"), false);
  out.insert(out.end(), v.begin(), v.end());
  return out;
}

std::vector<GroundAction> Named(const sim::PddlTask& task, const std::vector<ActionId>& plan) {
  std::vector<GroundAction> out;
  for (ActionId a : plan) out.push_back(task.info().actions[a]);
  return out;
}

// The lifted validator accepts the BFS plan; with its first step dropped it reports the step
// at which the grounded model finds the corrupted plan inapplicable (or the missing goal, as
// a BFS plan is shortest).
void CheckValidator(const sim::PddlTask& task, const std::vector<ActionId>& plan) {
  std::vector<GroundAction> steps = Named(task, plan);
  absl::Status ok = ValidatePlan(task.domain(), task.problem(), steps);
  EXPECT_TRUE(ok.ok()) << task.problem().name << ": " << ok;
  std::vector<ActionId> corrupted(plan.begin() + 1, plan.end());
  State s = task.info().initial;
  size_t failing = 0;
  for (size_t i = 0; i < corrupted.size() && failing == 0; ++i) {
    auto next = task.Step(s.view(), corrupted[i]);
    ASSERT_TRUE(next.ok());
    if (!next->has_value()) {
      failing = i + 1;
    } else {
      s = **next;
    }
  }
  absl::Status bad = ValidatePlan(task.domain(), task.problem(), Named(task, corrupted));
  ASSERT_FALSE(bad.ok()) << task.problem().name;
  EXPECT_EQ(bad.code(), absl::StatusCode::kFailedPrecondition);
  if (failing > 0) {
    std::string prefix = absl::StrCat("step ", failing, " of ", corrupted.size(), " ",
                                      task.info().actions[corrupted[failing - 1]].ToString(),
                                      ": unmet precondition");
    EXPECT_EQ(std::string(bad.message()).rfind(prefix, 0), 0u) << bad.message() << " vs " << prefix;
  } else {
    EXPECT_EQ(std::string(bad.message()).rfind("after ", 0), 0u) << bad.message();
  }
}

// On a seeded random walk, the grounded model and the lifted interpreter agree on which
// actions apply (over every type-correct binding of every schema) and on their successors.
void CheckAgainstLifted(const sim::PddlTask& task, uint32_t seed, int steps) {
  const Domain& d = task.domain();
  const Problem& p = task.problem();
  const TaskInfo& info = task.info();
  std::vector<GroundAction> all;
  for (const ActionSchema& a : d.actions) {
    std::vector<std::vector<std::string>> choices;
    for (const Parameter& param : a.params) {
      std::vector<std::string> names;
      for (const Object& o : p.objects) {
        if (d.IsSubtype(o.type, param.type)) names.push_back(o.name);
      }
      choices.push_back(names);
    }
    std::vector<size_t> idx(choices.size(), 0);
    bool empty = std::any_of(choices.begin(), choices.end(), [](auto& c) { return c.empty(); });
    while (!empty) {
      GroundAction g{a.name, {}};
      for (size_t i = 0; i < idx.size(); ++i) g.args.push_back(choices[i][idx[i]]);
      all.push_back(g);
      size_t k = 0;
      while (k < idx.size() && ++idx[k] == choices[k].size()) idx[k++] = 0;
      if (k == idx.size()) break;
    }
  }
  std::mt19937 rng(seed);
  State s = info.initial;
  for (int step = 0; step < steps; ++step) {
    std::vector<Atom> atoms = info.AtomsOf(s.view());
    std::vector<ActionId> applicable = task.ApplicableActions(s.view());
    std::vector<GroundAction> grounded_names = Named(task, applicable);
    std::vector<GroundAction> lifted;
    for (const GroundAction& g : all) {
      if (ApplicableLifted(d, p, atoms, g)) lifted.push_back(g);
    }
    std::sort(grounded_names.begin(), grounded_names.end());
    std::sort(lifted.begin(), lifted.end());
    ASSERT_EQ(grounded_names, lifted) << p.name << " step " << step;
    if (applicable.empty()) return;
    for (ActionId a : applicable) {
      auto next = task.Step(s.view(), a);
      ASSERT_TRUE(next.ok() && next->has_value());
      std::vector<Atom> got = info.AtomsOf((*next)->view());
      std::sort(got.begin(), got.end());
      auto want = ApplyLifted(d, p, atoms, info.actions[a]);
      ASSERT_TRUE(want.ok()) << want.status();
      ASSERT_EQ(got, *want) << p.name << " " << info.actions[a].ToString();
    }
    ActionId pick = applicable[rng() % applicable.size()];
    s = **task.Step(s.view(), pick);
  }
}

void CheckRoundTrips(const sim::PddlTask& task) {
  const Problem& p = task.problem();
  auto goal = p.GoalLiterals();
  ASSERT_TRUE(goal.has_value());
  std::vector<Object> objects(p.objects.begin() + task.domain().constants.size(), p.objects.end());
  std::string text = WriteProblem(task.domain().name, p.name, objects, p.init, *goal);
  auto back = ParseProblem(text, task.domain(), "written");
  ASSERT_TRUE(back.ok()) << back.status() << "\n" << text;
  EXPECT_EQ(back->name, p.name);
  EXPECT_EQ(back->objects, p.objects);
  EXPECT_EQ(back->init, p.init);
  EXPECT_EQ(back->GoalLiterals(), goal);
  // JSON state round trip of the initial state.
  NamedState named{task.info().objects, task.info().AtomsOf(task.info().initial.view())};
  auto parsed = StateFromJsonText(StateToJsonText(named), task.info().vocabulary);
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_EQ(*parsed, named);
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
    CheckValidator(*task, *plan);
  }
}

// Every state reachable (up to 20,000 of them, breadth first) from the start of the ProDG,
// PDDLGym and ViPlan simple problems has at most one atom of each mutex group the world names.
TEST(PddlDataTest, MutexGroupsHoldInReachableStates) {
  std::vector<Pair> pairs = ProdgPairs();
  std::vector<Pair> gym = PddlgymTrainPairs();
  pairs.insert(pairs.end(), gym.begin(), gym.end());
  const size_t strips = pairs.size();
  // ViPlan's moves delete only conditionally, which the synthesis does not prove invariants
  // from: no groups there, but whatever is named must hold.
  const std::string viplan = SharedDataPath("viplan/blocksworld");
  std::vector<Pair> vp = PairsOf(viplan + "/domain.pddl", viplan + "/problems/simple", false);
  pairs.insert(pairs.end(), vp.begin(), vp.end());
  size_t with_groups = 0;
  for (const Pair& p : pairs) {
    auto task = CompileOrFail(p);
    if (task == nullptr) continue;
    const TaskInfo& info = task->info();
    with_groups += !info.mutex_groups.empty();
    std::vector<std::vector<uint64_t>> states{info.initial.bits};
    absl::flat_hash_set<std::vector<uint64_t>> seen{info.initial.bits};
    ExpandResult out;
    for (size_t head = 0; head < states.size() && states.size() < 20'000; ++head) {
      const std::vector<uint64_t> current = states[head];
      for (const std::vector<AtomId>& g : info.mutex_groups) {
        size_t holding = 0;
        for (AtomId a : g) holding += TestBit(current, a);
        ASSERT_LE(holding, 1u) << p.problem << ": a group starting "
                               << info.atoms[g.front()].ToString();
      }
      StateView view{current, {}};
      ASSERT_TRUE(task->Expand({&view, 1}, out).ok());
      for (size_t j = 0; j < out.num_successors(); ++j) {
        std::vector<uint64_t> bits(out.successor(j).bits.begin(), out.successor(j).bits.end());
        if (seen.insert(bits).second) states.push_back(std::move(bits));
      }
    }
  }
  EXPECT_GE(with_groups, strips);  // every STRIPS domain here has some
}

// PDDLGym Blocksworld: every block's position (on another, on the table or held) is one group,
// so its 441 fluent atoms with 20 blocks pack into 20 fields of 5 bits and 21 single bits.
TEST(PddlDataTest, BlocksworldGroupsAreTheBlocksPositions) {
  auto pairs = PairsOf(SharedDataPath("pddlgym/blocks_medium.pddl"),
                       SharedDataPath("pddlgym/blocks_medium"), false);
  ASSERT_FALSE(pairs.empty());
  auto task = CompileOrFail(pairs.front());
  ASSERT_NE(task, nullptr);
  const TaskInfo& info = task->info();
  std::vector<std::string> blocks;
  for (const Object& o : info.objects) blocks.push_back(o.name);
  // Each group holds every on atom of one block, above or below it, or (on a holding and
  // handempty group) none; together they hold every on atom.
  size_t on_atoms = 0, grouped_on = 0;
  for (const Atom& a : info.atoms) on_atoms += a.predicate == "on";
  for (const std::vector<AtomId>& g : info.mutex_groups) {
    std::set<std::string> predicates;
    for (AtomId a : g) predicates.insert(info.atoms[a].predicate);
    grouped_on += std::count_if(g.begin(), g.end(),
                                [&](AtomId a) { return info.atoms[a].predicate == "on"; });
    if (predicates.count("on") != 0) {
      EXPECT_GE(g.size(), blocks.size() - 1) << info.atoms[g.front()].ToString();
    }
  }
  EXPECT_EQ(grouped_on, on_atoms);
  EXPECT_GE(info.mutex_groups.size(), blocks.size());
}

TEST(PddlDataTest, BlocksMediumCompiles) {
  auto pairs = PairsOf(SharedDataPath("pddlgym/blocks_medium.pddl"),
                       SharedDataPath("pddlgym/blocks_medium"), false);
  ASSERT_EQ(pairs.size(), 40u);
  for (const Pair& p : pairs) {
    auto task = CompileOrFail(p);
    if (task == nullptr) continue;
    EXPECT_GT(task->info().actions.size(), 0u);
    EXPECT_FALSE(task->ApplicableActions(task->info().initial.view()).empty());
  }
}

TEST(PddlDataTest, ViplanSimpleBfsLengths) {
  std::string base = SharedDataPath("viplan/blocksworld");
  auto pairs = PairsOf(base + "/domain.pddl", base + "/problems/simple", false);
  ASSERT_EQ(pairs.size(), 25u);
  std::vector<size_t> lengths;
  for (const Pair& p : pairs) {
    auto task = CompileOrFail(p);
    ASSERT_NE(task, nullptr);
    auto plan = Bfs(*task);
    ASSERT_TRUE(plan.has_value()) << p.problem;
    lengths.push_back(plan->size());
    CheckValidator(*task, *plan);
  }
  EXPECT_EQ(*std::min_element(lengths.begin(), lengths.end()), 3u);
  EXPECT_EQ(*std::max_element(lengths.begin(), lengths.end()), 5u);
  double mean = std::accumulate(lengths.begin(), lengths.end(), 0.0) / lengths.size();
  EXPECT_NEAR(mean, 3.64, 1e-9);
}

TEST(PddlDataTest, ViplanOtherProblemsCompile) {
  std::string base = SharedDataPath("viplan/blocksworld");
  std::vector<Pair> pairs = PairsOf(base + "/domain.pddl", base + "/problems", true);
  auto extra = PairsOf(base + "/domain.pddl", base + "/extra", false);
  pairs.insert(pairs.end(), extra.begin(), extra.end());
  ASSERT_GE(pairs.size(), 25u + 10u + 1u + 3u);
  for (const Pair& p : pairs) CompileOrFail(p);
}

TEST(PddlDataTest, HouseholdTasksParseAndGround) {
  std::string base = SharedDataPath("viplan/household");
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

namespace symbolizer::pddl {
namespace {

std::vector<Pair> AllSmallPairs() {
  std::vector<Pair> pairs = ProdgPairs();
  std::vector<Pair> gym = PddlgymTrainPairs();
  pairs.insert(pairs.end(), gym.begin(), gym.end());
  std::string vb = SharedDataPath("viplan/blocksworld");
  for (const auto& v : {PairsOf(vb + "/domain.pddl", vb + "/problems", true),
                        PairsOf(vb + "/domain.pddl", vb + "/extra", false),
                        PairsOf(SharedDataPath("viplan/household/domain.pddl"),
                                SharedDataPath("viplan/household/simple"), false)}) {
    pairs.insert(pairs.end(), v.begin(), v.end());
  }
  return pairs;
}

TEST(PddlDataTest, GroundedModelAgreesWithLiftedSemantics) {
  uint32_t seed = 1;
  for (const Pair& p : AllSmallPairs()) {
    auto task = CompileOrFail(p);
    if (task == nullptr) continue;
    CheckAgainstLifted(*task, seed++, 12);
  }
}

TEST(PddlDataTest, WriterAndJsonRoundTrips) {
  for (const Pair& p : AllSmallPairs()) {
    auto task = CompileOrFail(p);
    if (task == nullptr) continue;
    CheckRoundTrips(*task);
  }
}

}  // namespace
}  // namespace symbolizer::pddl
