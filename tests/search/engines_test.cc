// Every engine on explicit fixtures: optimal lengths where the engine is optimal, validated
// plans, unsolvable instances, budgets, deadline, cancellation, batching, determinism and bad
// input.
#include <algorithm>
#include <string>
#include <tuple>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/time/time.h"
#include "core/search/engine.h"
#include "core/search/evaluator.h"
#include "core/search/search.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/search/fixtures.h"

namespace symbolizer {
namespace {

using testing_search::FnSuccessors;
using testing_search::Grid;
using testing_search::Maze;
using testing_search::Switches;

// Every registered engine: a new one is run by every test here without being named.
const std::vector<std::string> kAllEngines = search::EngineRegistry().Names();

SearchResult Search(const std::string& engine, const TaskInfo& task, FnSuccessors& succ,
                    const SearchControl& control = {}, const EngineOptions& options = {}) {
  absl::StatusOr<SearchResult> r = RunSearch(engine, options, task, succ, control);
  EXPECT_TRUE(r.ok()) << engine << ": " << r.status();
  return r.ok() ? *r : SearchResult{};
}

TEST(EngineRegistry, ListsEveryEngineSortedWithDescriptionsAndOptions) {
  std::vector<EngineInfo> engines = ListEngines();
  std::vector<std::string> names;
  for (const EngineInfo& e : engines) {
    names.push_back(e.name);
    EXPECT_FALSE(e.description.empty()) << e.name;
    EXPECT_EQ(e.description.find('\n'), std::string::npos) << e.name;
    // The schema says the options; a description listing them by hand would drift.
    EXPECT_EQ(e.description.find("option"), std::string::npos) << e.name;
    EXPECT_EQ(e.options.size(), search::EngineRegistry().Find(e.name)->options.size()) << e.name;
    for (const OptionSpec& o : e.options) EXPECT_FALSE(o.doc.empty()) << e.name << " " << o.name;
  }
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  EXPECT_EQ(names, kAllEngines);
  EXPECT_GE(names.size(), 11u);
  EXPECT_NE(std::find(names.begin(), names.end(), kDefaultEngine), names.end());
  // The engines the paper and the docs name are there.
  for (const char* name : {"anytime", "astar", "bfs", "bfws", "gbfs", "gbfs-custom", "gbfs-novelty",
                           "iw1", "iw2", "siw", "symbolizer"}) {
    EXPECT_NE(search::EngineRegistry().Find(name), nullptr) << name;
  }
}

TEST(EngineRegistry, EveryOptionAtItsDefaultRunsAsNoOptionAndUnknownOnesNameTheSchema) {
  Grid g = Maze();
  TaskInfo task = g.Task();
  for (const search::Engines::Entry& e : search::EngineRegistry().entries()) {
    EngineOptions defaults;
    for (const OptionSpec& o : e.options) {
      if (!o.default_text.empty()) defaults[o.name] = o.default_text;
    }
    FnSuccessors a(g.Fn()), b(g.Fn());
    SearchControl control;
    control.budget.max_expansions = 500;  // anytime: ends on the budget, not on the clock
    SearchResult plain = Search(e.name, task, a, control);
    SearchResult given = Search(e.name, task, b, control, defaults);
    EXPECT_EQ(plain.plan, given.plan) << e.name;
    EXPECT_EQ(plain.stats.expanded, given.stats.expanded) << e.name;
    auto bad = RunSearch(e.name, {{"no_such_option", "1"}}, task, a, {});
    EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument) << e.name;
    EXPECT_THAT(std::string(bad.status().message()),
                ::testing::HasSubstr(absl::StrCat("engine ", e.name, " has no option")));
    for (const OptionSpec& o : e.options) {
      EXPECT_THAT(std::string(bad.status().message()), ::testing::HasSubstr(o.name)) << e.name;
    }
  }
}

TEST(EngineRegistry, EveryHeuristicRunsInEveryEngineThatTakesOne) {
  Grid g = Maze();
  TaskInfo task = g.Task();
  const std::vector<std::string> heuristics = search::HeuristicRegistry().Names();
  EXPECT_EQ(heuristics, (std::vector<std::string>{"blind", "goalcount"}));
  int engines_with_heuristic = 0;
  for (const search::Engines::Entry& e : search::EngineRegistry().entries()) {
    const bool takes = std::any_of(e.options.begin(), e.options.end(),
                                   [](const OptionSpec& o) { return o.name == "heuristic"; });
    if (!takes) continue;
    ++engines_with_heuristic;
    for (const std::string& h : heuristics) {
      FnSuccessors succ(g.Fn());
      SearchResult r = Search(e.name, task, succ, {}, {{"heuristic", h}});
      EXPECT_EQ(r.outcome, SearchOutcome::kSolved) << e.name << " " << h;
      EXPECT_TRUE(succ.Validates(task, r.plan)) << e.name << " " << h;
    }
  }
  EXPECT_GE(engines_with_heuristic, 4);
  // Greedy search on a blind heuristic is one FIFO bucket: breadth-first, so a shortest plan.
  FnSuccessors succ(g.Fn());
  SearchResult r = Search("gbfs", task, succ, {}, {{"heuristic", "blind"}});
  EXPECT_EQ(static_cast<int>(r.plan.size()), g.Distance());
}

TEST(EngineRegistry, UnknownEngineAndBadOptionsAreInvalidArgument) {
  Grid g = Maze();
  TaskInfo task = g.Task();
  FnSuccessors succ(g.Fn());
  auto r = RunSearch("dijkstra", {}, task, succ, {});
  EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(r.status().message()), ::testing::HasSubstr("bfws"));
  r = RunSearch("astar", {{"heuristic", "ff"}}, task, succ, {});
  EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
  r = RunSearch("bfs", {{"width", "2"}}, task, succ, {});
  EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
  r = RunSearch("bfws", {{"width", "3"}}, task, succ, {});
  EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(r.status().message(),
            "engine bfws: option width=3 must be an integer in [1, 2], default 2");
  r = RunSearch("symbolizer", {{"weight", "x"}}, task, succ, {});
  EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
  r = RunSearch("anytime", {{"weight", "2"}}, task, succ, {});
  EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
  r = RunSearch("gbfs", {{"batch", "0"}}, task, succ, {});
  EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
  r = RunSearch("astar", {{"bound", "-3"}}, task, succ, {});
  EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(succ.calls(), 0);
}

TEST(EngineRegistry, MalformedTaskIsInvalidArgument) {
  Grid g = Maze();
  TaskInfo task = g.Task();
  FnSuccessors succ(g.Fn());
  TaskInfo bad = task;
  bad.initial.bits.push_back(0);
  EXPECT_EQ(RunSearch("bfs", {}, bad, succ, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
  bad = task;
  bad.goal.push_back(GoalLiteral{999});
  EXPECT_EQ(RunSearch("bfs", {}, bad, succ, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
  bad = task;
  bad.initial.bits[0] |= uint64_t{1} << 63;  // past the 20 atoms
  EXPECT_EQ(RunSearch("gbfs", {}, bad, succ, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(Engines, OptimalEnginesFindShortestPathInMaze) {
  Grid g = Maze();
  const int optimal = g.Distance();
  ASSERT_GT(optimal, 10);
  TaskInfo task = g.Task();
  for (auto [engine, options] : std::vector<std::pair<std::string, EngineOptions>>{
           {"bfs", {}}, {"astar", {{"heuristic", "blind"}}}, {"astar", {}}}) {
    FnSuccessors succ(g.Fn());
    SearchResult r = Search(engine, task, succ, {}, options);
    EXPECT_EQ(r.outcome, SearchOutcome::kSolved) << engine;
    EXPECT_EQ(static_cast<int>(r.plan.size()), optimal) << engine;
    EXPECT_TRUE(succ.Validates(task, r.plan)) << engine;
    EXPECT_EQ(r.stats.expanded, succ.states_expanded()) << engine;
    EXPECT_EQ(r.stats.successor_calls, succ.calls()) << engine;
  }
  // Engines that can tell say the plan is optimal; goal-count A* cannot.
  for (auto [engine, options, proven] : std::vector<std::tuple<std::string, EngineOptions, bool>>{
           {"bfs", {}, true},
           {"astar", {{"heuristic", "blind"}}, true},
           {"astar", {}, false},
           {"anytime", {}, true}}) {
    FnSuccessors succ(g.Fn());
    SearchResult r = Search(engine, task, succ, {}, options);
    EXPECT_EQ(static_cast<int>(r.plan.size()), optimal) << engine;
    EXPECT_EQ(r.proven_optimal, proven) << engine;
    ASSERT_FALSE(r.improvements.empty()) << engine;
    EXPECT_EQ(r.improvements.back().length, optimal) << engine;
  }
  // A bound at the optimum still finds it; one step less leaves no plan.
  for (const std::string engine : {"astar", "gbfs", "bfws", "symbolizer"}) {
    FnSuccessors succ(g.Fn()), succ2(g.Fn());
    SearchResult r = Search(engine, task, succ, {}, {{"bound", std::to_string(optimal)}});
    EXPECT_EQ(r.outcome, SearchOutcome::kSolved) << engine;
    EXPECT_EQ(static_cast<int>(r.plan.size()), optimal) << engine;
    r = Search(engine, task, succ2, {}, {{"bound", std::to_string(optimal - 1)}});
    EXPECT_EQ(r.outcome, SearchOutcome::kUnsolvable) << engine;
  }
}

TEST(Engines, EveryEngineSolvesAndValidatesOnMazeAndOpenGrid) {
  Grid open;
  open.rows = std::vector<std::string>(7, std::string(9, '.'));
  open.sx = 0, open.sy = 0, open.gx = 8, open.gy = 6;
  for (const Grid& g : {Maze(), open}) {
    TaskInfo task = g.Task();
    for (const std::string& engine : kAllEngines) {
      FnSuccessors succ(g.Fn());
      SearchResult r = Search(engine, task, succ);
      if (engine == "iw1") {
        // Reaching a cell is a conjunction of two coordinates: width 2. IW(1) may give up.
        EXPECT_TRUE(r.outcome == SearchOutcome::kSolved || r.outcome == SearchOutcome::kIncomplete);
        if (r.outcome != SearchOutcome::kSolved) continue;
      }
      EXPECT_EQ(r.outcome, SearchOutcome::kSolved) << engine;
      EXPECT_TRUE(succ.Validates(task, r.plan)) << engine;
      EXPECT_GE(static_cast<int>(r.plan.size()), g.Distance()) << engine;
      EXPECT_GT(r.stats.stored_states, 0) << engine;
      EXPECT_GT(r.stats.peak_memory_bytes, 0) << engine;
      EXPECT_GE(r.stats.generated, r.stats.duplicates) << engine;
    }
  }
}

TEST(Engines, InitialStateAlreadyGoalGivesEmptyPlan) {
  Grid g = Maze();
  g.gx = g.sx;
  g.gy = g.sy;
  TaskInfo task = g.Task();
  for (const std::string& engine : kAllEngines) {
    FnSuccessors succ(g.Fn());
    SearchResult r = Search(engine, task, succ);
    EXPECT_EQ(r.outcome, SearchOutcome::kSolved) << engine;
    EXPECT_TRUE(r.plan.empty()) << engine;
  }
}

TEST(Engines, UnreachableGoalIsUnsolvableOrIncomplete) {
  Grid g = Maze();
  g.rows[4][4] = '.';
  g.rows[4][5] = '#';
  g.rows[5][4] = '#';  // wall the goal cell (4,4) in
  g.gx = 4;
  g.gy = 4;
  ASSERT_EQ(g.Distance(), -1);
  TaskInfo task = g.Task();
  for (const std::string& engine : kAllEngines) {
    FnSuccessors succ(g.Fn());
    SearchResult r = Search(engine, task, succ);
    const bool incomplete_engine = engine == "iw1" || engine == "iw2" || engine == "siw";
    EXPECT_EQ(r.outcome,
              incomplete_engine ? SearchOutcome::kIncomplete : SearchOutcome::kUnsolvable)
        << engine;
    EXPECT_TRUE(r.plan.empty()) << engine;
  }
  // Complete engines explored the whole reachable space: every free cell but the walled one.
  FnSuccessors succ(g.Fn());
  SearchResult r = Search("bfs", task, succ);
  int free_cells = 0;
  for (const std::string& row : g.rows)
    free_cells += static_cast<int>(std::count(row.begin(), row.end(), '.'));
  EXPECT_EQ(r.stats.stored_states, free_cells - 1);
  EXPECT_EQ(r.stats.expanded, free_cells - 1);
}

TEST(Engines, NegativeGoalLiteralsAndWidthEngines) {
  Switches sw;
  sw.n = 10;
  sw.initially_on = {1, 4};
  sw.want_on = {0, 2, 3, 7, 9};
  sw.want_off = {1};
  TaskInfo task = sw.Task();
  for (const std::string& engine : kAllEngines) {
    FnSuccessors succ(sw.Fn());
    SearchResult r = Search(engine, task, succ);
    if (engine == "iw1" || engine == "iw2") {
      // Turning a switch off adds no atom, so plain IW prunes it: it may give up here.
      EXPECT_TRUE(r.outcome == SearchOutcome::kSolved || r.outcome == SearchOutcome::kIncomplete);
      if (r.outcome != SearchOutcome::kSolved) continue;
    }
    EXPECT_EQ(r.outcome, SearchOutcome::kSolved) << engine;
    EXPECT_TRUE(succ.Validates(task, r.plan)) << engine;
    if (engine == "bfs" || engine == "astar" || engine == "siw" || engine == "gbfs") {
      EXPECT_EQ(r.plan.size(), 6u) << engine;  // 5 switches on, 1 off; every step is progress
    }
  }
  // IW(1) prunes: far fewer states than the 2^10 of bfs.
  FnSuccessors a(sw.Fn()), b(sw.Fn());
  SearchResult bfs = Search("bfs", task, a);
  SearchResult iw1 = Search("iw1", task, b);
  EXPECT_GT(iw1.stats.pruned_by_novelty, 0);
  EXPECT_LT(iw1.stats.stored_states, bfs.stats.stored_states);
  EXPECT_EQ(bfs.stats.pruned_by_novelty, 0);
}

TEST(Engines, IwStoresAtMostOneStatePerNewTupleAndIsIncomplete) {
  // All 12 switches on from all off needs depth 12; IW(1) keeps only states with a new atom,
  // IW(2) only states with a new pair, so both give up (INCOMPLETE) within their bounds.
  Switches sw;
  sw.n = 12;
  sw.want_on = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
  TaskInfo task = sw.Task();
  FnSuccessors succ(sw.Fn());
  SearchResult r = Search("iw1", task, succ);
  EXPECT_EQ(r.outcome, SearchOutcome::kIncomplete);
  EXPECT_LE(r.stats.stored_states, 1 + sw.n);
  FnSuccessors succ2(sw.Fn());
  SearchResult r2 = Search("iw2", task, succ2);
  EXPECT_EQ(r2.outcome, SearchOutcome::kIncomplete);
  EXPECT_LE(r2.stats.stored_states, 1 + sw.n + sw.n * (sw.n - 1) / 2);
  EXPECT_GT(r2.stats.stored_states, r.stats.stored_states);
  // SIW serializes the goal and solves it with one IW(1) step per switch.
  FnSuccessors succ3(sw.Fn());
  SearchResult r3 = Search("siw", task, succ3);
  EXPECT_EQ(r3.outcome, SearchOutcome::kSolved);
  EXPECT_EQ(r3.plan.size(), 12u);
  EXPECT_TRUE(succ3.Validates(task, r3.plan));
}

TEST(Budgets, ExpansionGenerationAndCallLimits) {
  Switches sw;
  sw.n = 14;
  sw.want_on = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13};
  sw.want_off = {};
  TaskInfo task = sw.Task();
  for (const std::string engine : {"bfs", "astar", "symbolizer"}) {
    for (size_t batch : {1u, 5u}) {
      SearchControl c;
      c.budget.max_expansions = 37;
      FnSuccessors succ(sw.Fn(), batch);
      EngineOptions opts;
      if (engine == "astar") opts = {{"heuristic", "blind"}};
      SearchResult r = Search(engine, task, succ, c, opts);
      EXPECT_EQ(r.outcome, SearchOutcome::kBudgetExhausted) << engine;
      EXPECT_EQ(r.stats.expanded, 37) << engine << " batch " << batch;
      EXPECT_EQ(succ.states_expanded(), 37);

      c = {};
      c.budget.max_generated = 100;
      FnSuccessors succ2(sw.Fn(), batch);
      r = Search(engine, task, succ2, c, opts);
      EXPECT_EQ(r.outcome, SearchOutcome::kBudgetExhausted) << engine;
      EXPECT_GE(r.stats.generated, 100);
      EXPECT_LT(r.stats.generated, 100 + 14 * static_cast<int64_t>(batch));

      c = {};
      c.budget.max_successor_calls = 3;
      FnSuccessors succ3(sw.Fn(), batch);
      r = Search(engine, task, succ3, c, opts);
      EXPECT_EQ(r.outcome, SearchOutcome::kBudgetExhausted) << engine;
      EXPECT_EQ(succ3.calls(), 3);
      EXPECT_EQ(r.stats.successor_calls, 3);
    }
  }
}

TEST(Budgets, MemoryLimit) {
  Switches sw;
  sw.n = 20;
  for (int i = 0; i < 20; ++i) sw.want_on.push_back(i);
  sw.want_off = {};
  TaskInfo task = sw.Task();
  SearchControl c;
  c.budget.max_memory_bytes = 4 << 20;
  FnSuccessors succ(sw.Fn());
  SearchResult r = Search("bfs", task, succ, c);
  EXPECT_EQ(r.outcome, SearchOutcome::kBudgetExhausted);
  EXPECT_GT(r.stats.peak_memory_bytes, 4 << 20);
  EXPECT_LT(r.stats.peak_memory_bytes, 64 << 20);
}

TEST(Budgets, WallTimeDeadlineAndCancellation) {
  Switches sw;
  sw.n = 20;  // 2^20 states: far more than these limits allow
  for (int i = 0; i < 20; ++i) sw.want_on.push_back(i);
  sw.want_off = {};
  TaskInfo task = sw.Task();
  auto slow = [&sw](const State& s, std::vector<std::pair<ActionId, State>>& out) {
    absl::SleepFor(absl::Microseconds(200));
    sw.Fn()(s, out);
  };
  {
    SearchControl c;
    c.budget.max_time = absl::Milliseconds(50);
    FnSuccessors succ(slow);
    const absl::Time start = absl::Now();
    SearchResult r = Search("bfs", task, succ, c);
    EXPECT_EQ(r.outcome, SearchOutcome::kTimeLimit);
    EXPECT_LT(absl::Now() - start, absl::Seconds(2));
    EXPECT_GE(r.stats.search_seconds, 0.05);
  }
  {
    SearchControl c;
    c.deadline = Deadline::In(absl::Milliseconds(30));
    FnSuccessors succ(slow);
    SearchResult r = Search("symbolizer", task, succ, c);
    EXPECT_EQ(r.outcome, SearchOutcome::kTimeLimit);
  }
  {
    CancellationFlag cancel;
    cancel.Cancel();
    SearchControl c;
    c.cancel = &cancel;
    FnSuccessors succ(sw.Fn());
    SearchResult r = Search("gbfs", task, succ, c);
    EXPECT_EQ(r.outcome, SearchOutcome::kCancelled);
    EXPECT_EQ(succ.calls(), 0);
  }
  for (const std::string engine : {"bfs", "symbolizer", "iw2"}) {
    // The flag flips mid-search (as when another thread cancels): polled before every step.
    CancellationFlag cancel;
    SearchControl c;
    c.cancel = &cancel;
    FnSuccessors succ(sw.Fn());
    succ.OnCall([&cancel](int64_t calls) {
      if (calls == 25) cancel.Cancel();
    });
    SearchResult r = Search(engine, task, succ, c);
    EXPECT_EQ(r.outcome, SearchOutcome::kCancelled) << engine;
    EXPECT_EQ(succ.calls(), 25) << engine;
  }
}

TEST(Budgets, ProgressIsReported) {
  Switches sw;
  sw.n = 16;
  for (int i = 0; i < 16; ++i) sw.want_on.push_back(i);
  sw.want_off = {};
  sw.initially_on = {};
  TaskInfo task = sw.Task();
  // A goal bfs reaches late: everything on needs depth 16, 2^16 states.
  SearchControl c;
  c.progress_interval = absl::Milliseconds(1);
  std::vector<SearchProgress> seen;
  c.on_progress = [&seen](const SearchProgress& p) { seen.push_back(p); };
  FnSuccessors succ([&sw](const State& s, std::vector<std::pair<ActionId, State>>& out) {
    absl::SleepFor(absl::Microseconds(20));
    sw.Fn()(s, out);
  });
  c.budget.max_expansions = 3000;
  SearchResult r = Search("bfs", task, succ, c);
  ASSERT_GE(seen.size(), 2u);
  for (size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i].expanded, seen[i - 1].expanded);
  EXPECT_EQ(seen.back().expanded, r.stats.expanded);
  EXPECT_LT(seen.back().best_goal_count, 16);
}

TEST(Engines, DeterministicRunToRunAndAcrossBatchSizesForBfs) {
  Grid g = Maze();
  TaskInfo task = g.Task();
  for (const std::string& engine : kAllEngines) {
    FnSuccessors a(g.Fn()), b(g.Fn());
    SearchResult r1 = Search(engine, task, a);
    SearchResult r2 = Search(engine, task, b);
    EXPECT_EQ(r1.plan, r2.plan) << engine;
    EXPECT_EQ(r1.stats.expanded, r2.stats.expanded) << engine;
    EXPECT_EQ(r1.stats.generated, r2.stats.generated) << engine;
    EXPECT_EQ(r1.stats.duplicates, r2.stats.duplicates) << engine;
    EXPECT_EQ(r1.stats.pruned_by_novelty, r2.stats.pruned_by_novelty) << engine;
    EXPECT_EQ(r1.stats.stored_states, r2.stats.stored_states) << engine;
  }
  Grid open;
  open.rows = std::vector<std::string>(12, std::string(12, '.'));
  open.sx = 0, open.sy = 0, open.gx = 11, open.gy = 9;
  TaskInfo open_task = open.Task();
  FnSuccessors one(open.Fn(), 1), many(open.Fn(), 16);
  SearchResult r1 = Search("bfs", open_task, one);
  SearchResult r16 = Search("bfs", open_task, many);
  EXPECT_EQ(r1.plan.size(), 20u);
  EXPECT_EQ(r16.plan.size(), 20u);
  EXPECT_GE(many.max_batch_seen(), 8u);  // the BFS frontier of a 12x12 grid
  EXPECT_LT(many.calls() * 4, one.calls());
  EXPECT_TRUE(many.Validates(open_task, r16.plan));
  for (const std::string& engine : kAllEngines) {
    if (engine == "iw1") continue;  // width 2 on grids (see above)
    FnSuccessors batched(open.Fn(), 8);
    SearchResult r = Search(engine, open_task, batched);
    EXPECT_EQ(r.outcome, SearchOutcome::kSolved) << engine;
    EXPECT_TRUE(batched.Validates(open_task, r.plan)) << engine;
    EXPECT_GT(batched.max_batch_seen(), 1u) << engine;
  }
}

TEST(Engines, GeneratorFailuresAreErrors) {
  Grid g = Maze();
  TaskInfo task = g.Task();
  for (const std::string& engine : kAllEngines) {
    FnSuccessors succ(g.Fn());
    succ.FailAfter(3);
    auto r = RunSearch(engine, {}, task, succ, {});
    EXPECT_EQ(r.status().code(), absl::StatusCode::kUnavailable) << engine;
    FnSuccessors bad(g.Fn());
    bad.Corrupt();
    r = RunSearch(engine, {}, task, bad, {});
    EXPECT_EQ(r.status().code(), absl::StatusCode::kInternal) << engine;
  }
}

TEST(Engines, SearchOutcomeNames) {
  EXPECT_STREQ(SearchOutcomeName(SearchOutcome::kSolved), "SOLVED");
  EXPECT_STREQ(SearchOutcomeName(SearchOutcome::kUnsolvable), "UNSOLVABLE");
  EXPECT_STREQ(SearchOutcomeName(SearchOutcome::kBudgetExhausted), "BUDGET_EXHAUSTED");
  EXPECT_STREQ(SearchOutcomeName(SearchOutcome::kTimeLimit), "TIME_LIMIT");
  EXPECT_STREQ(SearchOutcomeName(SearchOutcome::kCancelled), "CANCELLED");
  EXPECT_STREQ(SearchOutcomeName(SearchOutcome::kIncomplete), "INCOMPLETE");
}

}  // namespace
}  // namespace symbolizer
