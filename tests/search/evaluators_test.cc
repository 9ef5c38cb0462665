// The evaluator interface as an extension point: a heuristic written here (Manhattan distance
// on the grid fixture) plugs into the one best-first engine as a key tuple, and the engine
// calls evaluators as documented (every generated state once, expansions to the evaluators
// that observe them).
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "core/search/best_first.h"
#include "core/search/engine.h"
#include "core/search/evaluator.h"
#include "gtest/gtest.h"
#include "tests/search/fixtures.h"

namespace symbolizer::search {
namespace {

using testing_search::FnSuccessors;
using testing_search::Grid;
using testing_search::Maze;

// Distance to the goal cell ignoring walls (admissible); counts its calls.
class Manhattan : public Evaluator {
 public:
  explicit Manhattan(const Grid& grid) : grid_(grid) {}
  uint64_t Evaluate(const EvalState& s) override {
    ++evaluated_;
    int x = 0, y = 0;
    for (int i = 0; i < grid_.W(); ++i) x = Has(s, i) ? i : x;
    for (int j = 0; j < grid_.H(); ++j) y = Has(s, grid_.W() + j) ? j : y;
    return static_cast<uint64_t>(std::abs(x - grid_.gx) + std::abs(y - grid_.gy));
  }
  bool observes_expansions() const override { return true; }
  void Expanded(const uint64_t*, StateId, const StateRegistry&) override { ++expanded_; }

  int64_t evaluated_ = 0;
  int64_t expanded_ = 0;

 private:
  static bool Has(const EvalState& s, int atom) { return (s.bits[atom >> 6] >> (atom & 63)) & 1; }
  Grid grid_;
};

SearchResult Search(const TaskInfo& task, FnSuccessors& succ, BestFirstConfig config) {
  const SearchControl control;
  const EngineEnv env{task, succ, control};
  std::unique_ptr<Engine> engine = MakeBestFirst(env, std::move(config));
  absl::StatusOr<SearchResult> r = RunEngine(*engine, env);
  EXPECT_TRUE(r.ok()) << r.status();
  return r.ok() ? *r : SearchResult{};
}

TEST(Evaluators, ANewHeuristicIsAnEvaluatorInTheKeyTuple) {
  const Grid g = Maze();
  const TaskInfo task = g.Task();
  auto manhattan = std::make_shared<Manhattan>(g);
  FnSuccessors succ(g.Fn());
  SearchResult r = Search(task, succ, AstarConfig(manhattan, 1, false));
  EXPECT_EQ(r.outcome, SearchOutcome::kSolved);
  EXPECT_EQ(static_cast<int>(r.plan.size()), g.Distance());
  EXPECT_TRUE(succ.Validates(task, r.plan));
  // The engine evaluates the root and every new or reopened child (twice per state here: h is
  // in f and breaks ties), and shows it every expanded state.
  EXPECT_EQ(manhattan->evaluated_, 2 * (r.stats.generated - r.stats.duplicates + 1));
  EXPECT_EQ(manhattan->expanded_, r.stats.expanded);

  // On an open grid it is exact: better informed than blind A*, same optimal length.
  Grid open;
  open.rows = std::vector<std::string>(7, std::string(9, '.'));
  open.sx = 0, open.sy = 0, open.gx = 8, open.gy = 6;
  const TaskInfo open_task = open.Task();
  FnSuccessors informed_succ(open.Fn()), blind_succ(open.Fn());
  SearchResult informed =
      Search(open_task, informed_succ, AstarConfig(std::make_shared<Manhattan>(open), 1, false));
  SearchResult blind = Search(open_task, blind_succ, AstarConfig(BlindEvaluator(), 1, true));
  EXPECT_EQ(static_cast<int>(informed.plan.size()), open.Distance());
  EXPECT_EQ(blind.plan.size(), informed.plan.size());
  EXPECT_TRUE(blind.proven_optimal);
  EXPECT_FALSE(informed.proven_optimal);
  EXPECT_LT(informed.stats.expanded * 3, blind.stats.expanded);
}

TEST(Evaluators, KeyTuplesCompose) {
  const Grid g = Maze();
  const TaskInfo task = g.Task();
  // (g) with the goal tested at expansion is uniform-cost search: a shortest plan.
  BestFirstConfig uniform;
  uniform.key = {GEvaluator()};
  FnSuccessors a(g.Fn());
  EXPECT_EQ(static_cast<int>(Search(task, a, uniform).plan.size()), g.Distance());
  // Larger g first turns the same tuple into a depth-first dive: a valid plan, none shorter.
  BestFirstConfig deep;
  deep.key = {LargerFirstEvaluator(GEvaluator())};
  deep.goal_at_generation = true;
  FnSuccessors b(g.Fn());
  SearchResult dive = Search(task, b, deep);
  EXPECT_EQ(dive.outcome, SearchOutcome::kSolved);
  EXPECT_TRUE(b.Validates(task, dive.plan));
  EXPECT_GE(static_cast<int>(dive.plan.size()), g.Distance());
  // A weighted sum of evaluators is an evaluator.
  BestFirstConfig weighted;
  weighted.key = {SumEvaluator({{GEvaluator(), 1}, {std::make_shared<Manhattan>(g), 3}})};
  FnSuccessors c(g.Fn());
  SearchResult w = Search(task, c, weighted);
  EXPECT_EQ(w.outcome, SearchOutcome::kSolved);
  EXPECT_TRUE(c.Validates(task, w.plan));
}

}  // namespace
}  // namespace symbolizer::search
