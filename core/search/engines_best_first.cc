// The named best-first engines as configurations of the one best-first engine (best_first.h):
// each is its key tuple, where it tests the goal and whether it reopens.
#include <memory>
#include <set>
#include <string>
#include <utility>

#include "core/search/best_first.h"
#include "core/search/evaluator.h"
#include "core/util/status_macros.h"

namespace symbolizer::search {
namespace {

using Made = absl::StatusOr<std::unique_ptr<Engine>>;

// Distinct goal literals: the goal count's range.
size_t NumGoalLiterals(const TaskInfo& task) {
  std::set<std::pair<AtomId, bool>> literals;
  for (const GoalLiteral& g : task.goal) literals.insert({g.atom, g.positive});
  return literals.size();
}

NoveltyParams Novelty(const Options& o, const EngineEnv& env, NoveltyRecord record) {
  NoveltyParams p;
  p.num_atoms = env.task.atoms.size();
  p.width = static_cast<int>(o.Int("width"));
  p.memory_bytes = NoveltyBytes(o);
  p.record = record;
  p.remember_ranks = o.Given("bound");  // a bound makes every engine reopen
  return p;
}

// The heuristic the options name (evaluator.h's registry).
absl::StatusOr<EvaluatorPtr> Heuristic(const Options& o, const EngineEnv& env) {
  SYM_ASSIGN_OR_RETURN(std::unique_ptr<Evaluator> h,
                       HeuristicRegistry().Create(o.String("heuristic"), {}, env.task));
  return EvaluatorPtr(std::move(h));
}

OptionSpec HeuristicOption() {
  return ChoiceOption("heuristic", "goalcount", HeuristicRegistry().Names(),
                      "the estimate h: a registered heuristic");
}
OptionSpec WeightOption() { return IntOption("weight", 1, 1, 1000, "f = g + weight * h"); }
OptionSpec WidthOption() { return IntOption("width", 2, 1, 2, "novelty width"); }

// The engine of `config` with the options' bound and batch.
Made Configured(const Options& o, const EngineEnv& env, BestFirstConfig config) {
  if (o.Given("bound")) config.bound = static_cast<uint32_t>(o.Int("bound"));
  config.batch = static_cast<size_t>(o.Int("batch"));
  return MakeBestFirst(env, std::move(config));
}

// An entry whose schema is `options` plus bound and batch, which every configuration takes.
void Add(Engines& engines, std::string name, std::string doc, OptionSchema options,
         Engines::Entry::Factory make) {
  options.push_back(BoundOption());
  options.push_back(BatchOption());
  engines.Add({std::move(name), std::move(doc), std::move(options), std::move(make)});
}

}  // namespace

BestFirstConfig BfwsConfig(const TaskInfo& task, int width, size_t novelty_bytes, bool reopen) {
  NoveltyParams p;
  p.num_atoms = task.atoms.size();
  p.width = width;
  p.memory_bytes = novelty_bytes;
  p.remember_ranks = reopen;
  BestFirstConfig c;
  EvaluatorPtr h = GoalCountEvaluator();
  c.key = {PartitionedNoveltyEvaluator(p, h, NumGoalLiterals(task) + 1), h};
  c.goal_at_generation = true;
  return c;
}

BestFirstConfig AstarConfig(EvaluatorPtr h, uint64_t weight, bool blind) {
  BestFirstConfig c;
  c.key = {SumEvaluator({{GEvaluator(), 1}, {h, weight}}), h};
  c.reopen = true;
  c.reopened_key_is_lower = true;
  c.first_goal_optimal = blind;
  return c;
}

void RegisterBestFirstEngines(Engines& engines) {
  Add(engines, "gbfs", "greedy best-first on h, FIFO ties, no reopening", {HeuristicOption()},
      [](const Options& o, const EngineEnv& env) -> Made {
        SYM_ASSIGN_OR_RETURN(EvaluatorPtr h, Heuristic(o, env));
        BestFirstConfig c;
        c.key = {h};
        return Configured(o, env, std::move(c));
      });
  Add(engines, "astar",
      "A*: f = g + weight * h, ties on smaller h; reopens on cheaper paths (blind h: optimal)",
      {HeuristicOption(), WeightOption()}, [](const Options& o, const EngineEnv& env) -> Made {
        SYM_ASSIGN_OR_RETURN(EvaluatorPtr h, Heuristic(o, env));
        return Configured(o, env,
                          AstarConfig(h, static_cast<uint64_t>(o.Int("weight")),
                                      o.String("heuristic") == "blind"));
      });
  Add(engines, "symbolizer",
      "the paper's A*+novelty: priority (g + h, g, novelty rank 1/2/3 of the expanded states)",
      {HeuristicOption(), WeightOption(),
       ChoiceOption("g_ties", "low", {"low", "high"}, "among equal f, smaller or larger g first"),
       WidthOption(), NoveltyMemoryOption()},
      [](const Options& o, const EngineEnv& env) -> Made {
        SYM_ASSIGN_OR_RETURN(EvaluatorPtr h, Heuristic(o, env));
        EvaluatorPtr g = GEvaluator();
        BestFirstConfig c;
        c.key = {SumEvaluator({{g, 1}, {h, static_cast<uint64_t>(o.Int("weight"))}}),
                 o.String("g_ties") == "high" ? LargerFirstEvaluator(g) : g,
                 NoveltyEvaluator(Novelty(o, env, NoveltyRecord::kOnExpansion))};
        c.reopen = true;
        c.reopened_key_is_lower = true;  // f first
        return Configured(o, env, std::move(c));
      });
  Add(engines, "gbfs-novelty", "greedy best-first on h, ties by novelty rank (width 1, then 2)",
      {HeuristicOption(), WidthOption(), NoveltyMemoryOption()},
      [](const Options& o, const EngineEnv& env) -> Made {
        SYM_ASSIGN_OR_RETURN(EvaluatorPtr h, Heuristic(o, env));
        BestFirstConfig c;
        c.key = {h, NoveltyEvaluator(Novelty(o, env, NoveltyRecord::kOnGeneration))};
        c.goal_at_generation = true;
        return Configured(o, env, std::move(c));
      });
  Add(engines, "bfws",
      "best-first width search: novelty w.r.t. the state's goal-count partition first, goal "
      "count second (BFWS(f5)-style)",
      {WidthOption(), NoveltyMemoryOption()}, [](const Options& o, const EngineEnv& env) -> Made {
        return Configured(o, env,
                          BfwsConfig(env.task, static_cast<int>(o.Int("width")), NoveltyBytes(o),
                                     o.Given("bound")));
      });
}

}  // namespace symbolizer::search
