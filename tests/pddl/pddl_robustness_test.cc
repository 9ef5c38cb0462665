// Bad input never crashes or hangs: randomly mutated data files either compile or fail with
// INVALID_ARGUMENT, and combinatorial groundings stop at the binding budget.
#include <random>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "core/pddl/grounded_task.h"
#include "core/pddl/pddl.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/pddl/pddl_world.h"
#include "tests/pddl/test_util.h"
#include "tests/testing/test_files.h"

namespace symbolizer::pddl {
namespace {

using ::testing::HasSubstr;

std::string Mutate(std::string text, std::mt19937& rng) {
  static constexpr char kAlphabet[] = "()?-: ;\nabcxyz=0";
  int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits && !text.empty(); ++e) {
    size_t at = rng() % text.size();
    switch (rng() % 4) {
      case 0:
        text.erase(at, 1 + rng() % 8);
        break;
      case 1:
        text.insert(at, 1, kAlphabet[rng() % (sizeof(kAlphabet) - 1)]);
        break;
      case 2: {
        size_t len = std::min<size_t>(1 + rng() % 40, text.size() - at);
        text.insert(rng() % text.size(), text.substr(at, len));
        break;
      }
      default:
        text[at] = kAlphabet[rng() % (sizeof(kAlphabet) - 1)];
        break;
    }
  }
  return text;
}

TEST(PddlRobustnessTest, MutatedFilesCompileOrFailCleanly) {
  struct Source {
    std::string domain, problem;
  };
  std::vector<Source> sources = {
      {"prodg/cooking/domain.pddl", "prodg/cooking/problems/problem3.pddl"},
      {"prodg/hanoi/domain.pddl", "prodg/hanoi/problems/problem2.pddl"},
      {"viplan/blocksworld/domain.pddl",
       "viplan/blocksworld/problems/simple/simple_problem_3.pddl"},
      {"viplan/household/domain.pddl", "viplan/household/simple/cleaning_out_drawers_simple.pddl"},
      {"pddlgym/blocks.pddl", "pddlgym/blocks/problem1.pddl"},
  };
  std::mt19937 rng(12345);
  int ok = 0, failed = 0;
  for (const Source& s : sources) {
    std::string domain = ReadTestFile(SharedDataPath(s.domain));
    std::string problem = ReadTestFile(SharedDataPath(s.problem));
    ASSERT_FALSE(domain.empty());
    ASSERT_FALSE(problem.empty());
    for (int i = 0; i < 150; ++i) {
      bool mutate_domain = i % 2 == 0;
      TaskSpec spec{"pddl", mutate_domain ? Mutate(domain, rng) : domain,
                    mutate_domain ? problem : Mutate(problem, rng), ""};
      auto task = sim::PddlTask::Compile(spec);
      if (!task.ok()) {
        EXPECT_EQ(task.status().code(), absl::StatusCode::kInvalidArgument) << task.status();
        ++failed;
        continue;
      }
      ++ok;
      ExpandResult out;
      StateView init = (*task)->info().initial.view();
      EXPECT_TRUE((*task)->Expand({&init, 1}, out).ok());
    }
  }
  // Both outcomes occur: the mutations are neither all harmless nor all fatal.
  EXPECT_GT(ok, 0);
  EXPECT_GT(failed, 0);
}

TEST(PddlRobustnessTest, CombinatorialGroundingHitsTheBudget) {
  absl::StatusOr<Domain> d = ParseDomain(R"(
    (define (domain wide) (:predicates (p ?a ?b ?c ?d ?e))
      (:action a :parameters (?a ?b ?c ?d ?e) :effect (p ?a ?b ?c ?d ?e))))");
  ASSERT_TRUE(d.ok()) << d.status();
  absl::StatusOr<Problem> p = ParseProblem(
      "(define (problem p) (:domain wide) (:objects o1 o2 o3 o4 o5 o6 o7 o8) (:goal (and)))", *d);
  ASSERT_TRUE(p.ok()) << p.status();
  GroundOptions options;
  options.max_bindings = 5000;  // 8^5 = 32768 bindings needed
  absl::StatusOr<GroundedTask> g = Ground(*d, *p, options);
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(g.status().message()), HasSubstr("too large to ground"));
  options.max_bindings = 40000;
  g = Ground(*d, *p, options);
  ASSERT_TRUE(g.ok()) << g.status();
  EXPECT_EQ(g->actions().size(), 32768u);
}

}  // namespace
}  // namespace symbolizer::pddl
