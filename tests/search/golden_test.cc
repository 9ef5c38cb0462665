// Golden runs: every registered engine (default options, plus option variants) on a fixed
// benchmark set, compared with tests/data/search_golden.tsv: outcome, expansions, generated and
// duplicate counts, novelty prunings, plan length and a hash of the plan's action ids. The file
// was recorded from the engines before they were recomposed from evaluators, so it proves that
// the named engines still search exactly as they did. Each run has an expansion budget, which
// also makes anytime deterministic (its improving ends on the budget, not on the clock).
//
// To record the file again (only when a search is meant to change, or for a new engine):
//   SYMBOLIZER_UPDATE_GOLDEN=1 build/tests/search/search_golden_test
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "core/search/search.h"
#include "gtest/gtest.h"
#include "sim/generators/instance_generators.h"
#include "tests/search/fixtures.h"
#include "tests/search/pddl_fixture.h"
#include "tests/testing/test_files.h"

namespace symbolizer {
namespace {

using testing_search::FnSuccessors;
using testing_search::WorldSuccessors;

constexpr int64_t kMaxExpansions = 20000;

std::string GoldenPath() {
  return std::string(SYMBOLIZER_SOURCE_DIR) + "/tests/data/search_golden.tsv";
}

// A deterministic stand-in for a caller's heuristic (a VLM, say): goal count plus a hash of the
// state, so gbfs-custom's order differs from gbfs's.
class HashedGoalCount : public StateEvaluator {
 public:
  absl::Status Evaluate(const TaskInfo& task, absl::Span<const StateView> states,
                        std::vector<int64_t>& values) override {
    for (const StateView& s : states) {
      uint64_t h = 1469598103934665603ull;
      for (uint64_t w : s.bits) h = (h ^ w) * 1099511628211ull;
      int64_t unsatisfied = 0;
      for (const GoalLiteral& g : task.goal) unsatisfied += s.Has(g.atom) != g.positive;
      values.push_back(2 * unsatisfied + static_cast<int64_t>((h >> 17) % 3));
    }
    return absl::OkStatus();
  }
};

struct Config {
  std::string engine;
  EngineOptions options;
  bool evaluator = true;  // gbfs-custom: with the caller's evaluator
  std::string Label() const {
    std::string label = engine;
    for (const auto& [k, v] : options) absl::StrAppend(&label, ":", k, "=", v);
    if (!evaluator) absl::StrAppend(&label, ":no-evaluator");
    return label;
  }
};

std::vector<Config> Configs() {
  std::vector<Config> out;
  // Anytime improves until its budget ends; a clock that cannot fire keeps it deterministic.
  const EngineOptions no_clock = {{"improve_seconds", "1000000"}};
  for (const EngineInfo& e : ListEngines()) {
    out.push_back({e.name, e.name == "anytime" ? no_clock : EngineOptions{}});
  }
  std::vector<Config> variants = {
      {"astar", {{"heuristic", "blind"}}},
      {"astar", {{"weight", "3"}}},
      {"astar", {{"weight", "2"}, {"bound", "14"}}},
      {"symbolizer", {{"g_ties", "high"}}},
      {"symbolizer", {{"weight", "2"}}},
      {"symbolizer", {{"width", "1"}}},
      {"symbolizer", {{"batch", "4"}}},
      {"bfws", {{"width", "1"}}},
      {"gbfs-novelty", {{"width", "1"}}},
      {"gbfs", {{"batch", "4"}}},
      {"gbfs", {{"bound", "20"}}},
      {"siw", {{"max_width", "1"}}},
      {"anytime", {{"improve_seconds", "1000000"}, {"batch", "4"}}},
      {"gbfs-custom", {}, false},
  };
  out.insert(out.end(), variants.begin(), variants.end());
  return out;
}

struct Instance {
  std::string name;
  TaskInfo task;
  std::unique_ptr<SuccessorGenerator> successors;
};

std::vector<Instance> Instances() {
  std::vector<Instance> out;
  auto add_pddl = [&out](const std::string& name, const std::string& domain,
                         const std::string& problem) {
    absl::StatusOr<std::shared_ptr<const sim::PddlTask>> task =
        testing_search::CompileText(domain, problem);
    if (!task.ok()) {
      ADD_FAILURE() << name << ": " << task.status();
      return;
    }
    out.push_back({name, (*task)->info(), std::make_unique<WorldSuccessors>(*task)});
  };
  const std::string blocks = ReadTestFile(testing_search::Pddlgym("blocks.pddl"));
  const std::string hanoi = ReadTestFile(testing_search::Pddlgym("hanoi.pddl"));
  for (const char* p : {"problem1", "problem3", "problem5", "problem7", "problem9"}) {
    add_pddl(absl::StrCat("pddlgym/blocks/", p), blocks,
             ReadTestFile(testing_search::Pddlgym(absl::StrCat("blocks/", p, ".pddl"))));
  }
  for (const char* p : {"problem0", "problem1", "problem2", "problem3"}) {
    add_pddl(absl::StrCat("pddlgym/hanoi/", p), hanoi,
             ReadTestFile(testing_search::Pddlgym(absl::StrCat("hanoi/", p, ".pddl"))));
  }
  const std::string medium = ReadTestFile(testing_search::Pddlgym("blocks_medium.pddl"));
  for (const char* p : {"problem0", "problem1"}) {
    add_pddl(absl::StrCat("pddlgym/blocks_medium/", p), medium,
             ReadTestFile(testing_search::Pddlgym(absl::StrCat("blocks_medium/", p, ".pddl"))));
  }
  for (auto [n, seed] : std::vector<std::pair<int, uint64_t>>{{10, 1}, {20, 2}, {40, 1}}) {
    add_pddl(absl::StrCat("gen-blocks-", n, "-s", seed), blocks,
             *sim::GenerateBlocksProblem(n, seed, sim::BlocksStyle::kPddlGym));
  }
  for (int n : {5, 7, 9})
    add_pddl(absl::StrCat("gen-hanoi-", n), hanoi, *sim::GenerateHanoiProblem(n));
  // The explicit fixtures: a maze (width 2) and switches with a negative goal literal.
  const testing_search::Grid maze = testing_search::Maze();
  out.push_back({"fixture/maze", maze.Task(), std::make_unique<FnSuccessors>(maze.Fn())});
  testing_search::Switches sw;
  sw.n = 10;
  sw.initially_on = {1, 4};
  sw.want_on = {0, 2, 3, 7, 9};
  sw.want_off = {1};
  out.push_back({"fixture/switches", sw.Task(), std::make_unique<FnSuccessors>(sw.Fn())});
  return out;
}

// One TSV row (without the key columns) of a run.
std::string Row(const SearchResult& r) {
  uint64_t hash = 1469598103934665603ull;  // FNV-1a over the action ids
  for (ActionId a : r.plan) hash = (hash ^ a) * 1099511628211ull;
  const SearchStats& s = r.stats;
  const bool solved = r.outcome == SearchOutcome::kSolved;
  return absl::StrCat(SearchOutcomeName(r.outcome), "\t", s.expanded, "\t", s.generated, "\t",
                      s.duplicates, "\t", s.pruned_by_novelty, "\t",
                      solved ? absl::StrCat(r.plan.size()) : "-", "\t",
                      solved ? absl::StrCat(hash) : "-", "\t", r.improvements.size());
}

constexpr char kHeader[] =
    "# instance\tconfig\toutcome\texpanded\tgenerated\tduplicates\tpruned\tplan_length\tplan_hash"
    "\tplans_found";

// instance \t config -> the rest of the row.
std::map<std::string, std::string> ReadGolden() {
  std::map<std::string, std::string> rows;
  std::ifstream in(GoldenPath());
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cols = absl::StrSplit(line, absl::MaxSplits('\t', 2));
    if (cols.size() == 3) rows[absl::StrCat(cols[0], "\t", cols[1])] = cols[2];
  }
  return rows;
}

TEST(SearchGolden, EveryEngineSearchesAsRecorded) {
  std::map<std::string, std::string> got;
  HashedGoalCount evaluator;
  for (Instance& inst : Instances()) {
    for (const Config& c : Configs()) {
      SearchControl control;
      control.budget.max_expansions = kMaxExpansions;
      if (c.evaluator) control.evaluator = &evaluator;
      absl::StatusOr<SearchResult> r =
          RunSearch(c.engine, c.options, inst.task, *inst.successors, control);
      ASSERT_TRUE(r.ok()) << inst.name << " " << c.Label() << ": " << r.status();
      got[absl::StrCat(inst.name, "\t", c.Label())] = Row(*r);
    }
  }
  if (std::getenv("SYMBOLIZER_UPDATE_GOLDEN") != nullptr) {
    std::ofstream out(GoldenPath());
    out << kHeader << "\n";
    for (const auto& [key, row] : got) out << key << "\t" << row << "\n";
    ASSERT_TRUE(out.good()) << GoldenPath();
    GTEST_SKIP() << "recorded " << got.size() << " rows to " << GoldenPath();
  }
  const std::map<std::string, std::string> want = ReadGolden();
  ASSERT_FALSE(want.empty()) << "cannot read " << GoldenPath();
  for (const auto& [key, row] : got) {
    auto it = want.find(key);
    if (it == want.end()) {
      ADD_FAILURE() << "no recorded row for " << key << " (a new engine or variant? record it)";
      continue;
    }
    EXPECT_EQ(row, it->second) << key << "\n  (" << kHeader << ")";
  }
  for (const auto& [key, row] : want) {
    EXPECT_TRUE(got.contains(key)) << "recorded row no longer run: " << key;
  }
}

}  // namespace
}  // namespace symbolizer
