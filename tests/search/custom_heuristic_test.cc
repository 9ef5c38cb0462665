// gbfs-custom with caller-supplied state evaluators: a perfect heuristic gives an optimal plan
// with few expansions, children reach the evaluator in batches (never the goal state), a
// misleading one still finds a valid plan, and evaluator failures or bad answers end the search
// with a status.
#include <cstdlib>
#include <vector>

#include "core/search/search.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/search/fixtures.h"

namespace symbolizer {
namespace {

using testing_search::FnSuccessors;
using testing_search::Grid;
using testing_search::Maze;

// Evaluates grid states with a function of (x, y); records every batch it gets.
class GridEvaluator : public StateEvaluator {
 public:
  GridEvaluator(const Grid& grid, std::function<int64_t(int, int)> f)
      : grid_(grid), f_(std::move(f)) {}

  absl::Status Evaluate(const TaskInfo& task, absl::Span<const StateView> states,
                        std::vector<int64_t>& values) override {
    if (fail_) return absl::UnavailableError("evaluator: model unreachable");
    batches_.push_back(states.size());
    for (const StateView& s : states) {
      int x = 0, y = 0;
      for (int i = 0; i < grid_.W(); ++i)
        if (s.Has(static_cast<AtomId>(i))) x = i;
      for (int j = 0; j < grid_.H(); ++j)
        if (s.Has(static_cast<AtomId>(grid_.W() + j))) y = j;
      if (task.IsGoal(s)) ++goal_states_seen_;
      values.push_back(f_(x, y));
    }
    if (short_answer_) values.pop_back();
    return absl::OkStatus();
  }

  Grid grid_;
  std::function<int64_t(int, int)> f_;
  std::vector<size_t> batches_;
  int goal_states_seen_ = 0;
  bool fail_ = false;
  bool short_answer_ = false;
};

// True remaining distance of every cell, by BFS from the goal.
std::function<int64_t(int, int)> PerfectDistance(const Grid& g) {
  return [g](int x, int y) {
    Grid from = g;
    from.sx = x;
    from.sy = y;
    return static_cast<int64_t>(from.Distance());
  };
}

TEST(CustomHeuristic, PerfectEvaluatorGivesAnOptimalPlanWithFewExpansions) {
  Grid maze = Maze();
  TaskInfo task = maze.Task();
  for (size_t batch : {1u, 8u}) {
    FnSuccessors succ(maze.Fn(), batch);
    GridEvaluator eval(maze, PerfectDistance(maze));
    SearchControl control;
    control.evaluator = &eval;
    absl::StatusOr<SearchResult> r = RunSearch("gbfs-custom", {}, task, succ, control);
    ASSERT_TRUE(r.ok()) << r.status();
    ASSERT_EQ(r->outcome, SearchOutcome::kSolved);
    EXPECT_TRUE(succ.Validates(task, r->plan));
    EXPECT_EQ(static_cast<int>(r->plan.size()), maze.Distance());
    if (batch == 1) {
      // Along the optimal path only: one expansion per step (the goal child ends the search).
      EXPECT_EQ(r->stats.expanded, maze.Distance());
    }
    EXPECT_EQ(eval.goal_states_seen_, 0);
    ASSERT_FALSE(eval.batches_.empty());
  }
}

// Runs gbfs-custom on `grid` with `eval` (none: null) and expects a plan the grid validates.
SearchResult ExpectSolved(Grid& grid, GridEvaluator* eval, size_t batch = 1) {
  TaskInfo task = grid.Task();
  FnSuccessors succ(grid.Fn(), batch);
  SearchControl control;
  control.evaluator = eval;
  absl::StatusOr<SearchResult> r = RunSearch("gbfs-custom", {}, task, succ, control);
  EXPECT_TRUE(r.ok()) << r.status();
  if (!r.ok()) return {};
  EXPECT_EQ(r->outcome, SearchOutcome::kSolved);
  EXPECT_TRUE(succ.Validates(task, r->plan));
  return *std::move(r);
}

TEST(CustomHeuristic, NewChildrenOfABatchAreEvaluatedTogether) {
  Grid open;
  open.rows = std::vector<std::string>(6, "......");
  open.sx = 0, open.sy = 0, open.gx = 5, open.gy = 5;
  GridEvaluator eval(open, [](int, int) { return 0; });  // no information at all
  ExpectSolved(open, &eval, 4);
  size_t largest = 0;
  for (size_t b : eval.batches_) largest = std::max(largest, b);
  EXPECT_GT(largest, 2u);  // several parents' children in one call
  EXPECT_EQ(eval.goal_states_seen_, 0);
}

TEST(CustomHeuristic, MisleadingEvaluatorStillFindsAValidPlan) {
  Grid maze = Maze();
  // Prefers cells far from the goal: the search is exhaustive but complete.
  GridEvaluator eval(maze, [](int x, int y) { return static_cast<int64_t>(20 - x - y); });
  ExpectSolved(maze, &eval);
}

TEST(CustomHeuristic, WithoutAnEvaluatorItIsGreedyOnGoalCount) {
  Grid maze = Maze();
  ExpectSolved(maze, nullptr);
}

TEST(CustomHeuristic, EvaluatorFailuresAndBadAnswersAreErrors) {
  Grid maze = Maze();
  TaskInfo task = maze.Task();
  auto run = [&](GridEvaluator& eval) {
    FnSuccessors succ(maze.Fn());
    SearchControl control;
    control.evaluator = &eval;
    return RunSearch("gbfs-custom", {}, task, succ, control).status();
  };
  GridEvaluator failing(maze, PerfectDistance(maze));
  failing.fail_ = true;
  EXPECT_EQ(run(failing).code(), absl::StatusCode::kUnavailable);
  GridEvaluator short_answer(maze, PerfectDistance(maze));
  short_answer.short_answer_ = true;
  EXPECT_EQ(run(short_answer).code(), absl::StatusCode::kInternal);
  GridEvaluator negative(maze, [](int, int) { return -1; });
  const absl::Status status = run(negative);
  EXPECT_EQ(status.code(), absl::StatusCode::kInternal);
  EXPECT_THAT(status.message(), ::testing::HasSubstr("negative"));

  FnSuccessors succ(maze.Fn());
  EXPECT_EQ(RunSearch("gbfs-custom", {{"width", "2"}}, task, succ, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace symbolizer
