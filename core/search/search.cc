// The engine registry and RunSearch. Engines are listed explicitly in one table built on each
// call (no static registration), each with a one-line description.
#include "core/search/search.h"

#include <algorithm>
#include <memory>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/search/engine.h"
#include "core/util/status_macros.h"

namespace symbolizer {
namespace {

using search::EngineEnv;
using Factory = absl::StatusOr<std::unique_ptr<search::Engine>> (*)(const std::string&,
                                                                    const EngineOptions&,
                                                                    const EngineEnv&);

struct EngineEntry {
  EngineInfo info;
  Factory make;
};

std::vector<EngineEntry> BuiltinEngines() {
  using search::MakeBestFirstEngine;
  using search::MakeWidthEngine;
  std::vector<EngineEntry> engines = {
      {{"anytime",
        "the default: a first plan with bfws, then weighted A* restarts (w = 5, 3, 2, 1) bounded "
        "by the best plan's length until the budget ends or one proves it optimal (options "
        "width, novelty_memory_mb, batch, improve_seconds)"},
       search::MakeAnytimeEngine},
      {{"astar",
        "A* on goal count (option heuristic=blind: admissible, optimal plan length); reopens on "
        "cheaper paths"},
       MakeBestFirstEngine},
      {{"bfs", "breadth-first search; optimal in plan length"}, MakeWidthEngine},
      {{"bfws",
        "best-first width search: novelty w.r.t. the state's goal-count partition first, goal "
        "count second (BFWS(f5)-style; options width, novelty_memory_mb)"},
       MakeBestFirstEngine},
      {{"gbfs", "greedy best-first on goal count, FIFO ties, no reopening"}, MakeBestFirstEngine},
      {{"gbfs-custom",
        "greedy best-first on a caller-supplied state evaluator (e.g. a VLM's estimate; the "
        "eval's vlm-heuristic baseline), ties by goal count; without one, goal count"},
       search::MakeCustomHeuristicEngine},
      {{"gbfs-novelty",
        "greedy best-first on goal count, ties by novelty rank (width 1, then 2)"},
       MakeBestFirstEngine},
      {{"iw1", "iterated width 1: breadth-first, pruning states with no new atom (incomplete)"},
       MakeWidthEngine},
      {{"iw2",
        "iterated width 2: breadth-first, pruning states with no new atom pair (incomplete)"},
       MakeWidthEngine},
      {{"siw",
        "serialized IW: IW(1), then IW(2), to each state with fewer unsatisfied goals "
        "(domain-independent; option max_width)"},
       MakeWidthEngine},
      {{"symbolizer",
        "the paper's A*+novelty: priority (g + goal count, g, novelty rank 1/2/3); options "
        "g_ties=low|high, weight, width"},
       MakeBestFirstEngine},
  };
  std::sort(engines.begin(), engines.end(),
            [](const EngineEntry& a, const EngineEntry& b) { return a.info.name < b.info.name; });
  return engines;
}

absl::Status CheckTask(const TaskInfo& task) {
  const size_t words = task.words_per_state();
  if (task.initial.bits.size() != words) {
    return absl::InvalidArgumentError(absl::StrCat("initial state has ", task.initial.bits.size(),
                                                   " words; the atom space needs ", words));
  }
  for (const GoalLiteral& g : task.goal) {
    if (g.atom >= task.atoms.size()) {
      return absl::InvalidArgumentError(absl::StrCat("goal literal names atom ", g.atom,
                                                     " outside the atom space (",
                                                     task.atoms.size(), " atoms)"));
    }
  }
  // Bits past the last atom must be clear, or equal states would hash apart.
  if (const size_t tail = task.atoms.size() % 64; tail != 0 && words > 0 &&
                                                  (task.initial.bits[words - 1] >> tail) != 0) {
    return absl::InvalidArgumentError("initial state sets bits outside the atom space");
  }
  return absl::OkStatus();
}

}  // namespace

const char* SearchOutcomeName(SearchOutcome outcome) {
  switch (outcome) {
    case SearchOutcome::kSolved:
      return "SOLVED";
    case SearchOutcome::kUnsolvable:
      return "UNSOLVABLE";
    case SearchOutcome::kBudgetExhausted:
      return "BUDGET_EXHAUSTED";
    case SearchOutcome::kTimeLimit:
      return "TIME_LIMIT";
    case SearchOutcome::kCancelled:
      return "CANCELLED";
    case SearchOutcome::kIncomplete:
      return "INCOMPLETE";
  }
  return "UNKNOWN";
}

std::vector<EngineInfo> ListEngines() {
  std::vector<EngineInfo> out;
  for (EngineEntry& e : BuiltinEngines()) out.push_back(std::move(e.info));
  return out;
}

absl::StatusOr<SearchResult> RunSearch(const std::string& name, const EngineOptions& options,
                                       const TaskInfo& task, SuccessorGenerator& successors,
                                       const SearchControl& control) {
  const std::vector<EngineEntry> engines = BuiltinEngines();
  auto it = std::find_if(engines.begin(), engines.end(),
                         [&](const EngineEntry& e) { return e.info.name == name; });
  if (it == engines.end()) {
    std::vector<std::string> names;
    for (const EngineEntry& e : engines) names.push_back(e.info.name);
    return absl::InvalidArgumentError(absl::StrCat("unknown search engine '", name,
                                                   "'; known engines: ", absl::StrJoin(names, ", ")));
  }
  SYM_RETURN_IF_ERROR(CheckTask(task));
  EngineEnv env{task, successors, control};
  SYM_ASSIGN_OR_RETURN(std::unique_ptr<search::Engine> engine, it->make(name, options, env));
  return search::RunEngine(*engine, env);
}

}  // namespace symbolizer
