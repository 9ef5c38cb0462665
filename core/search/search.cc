// The engine registry's one list, and RunSearch.
#include "core/search/search.h"

#include <algorithm>
#include <memory>

#include "absl/strings/str_cat.h"
#include "core/search/engine.h"
#include "core/util/status_macros.h"

namespace symbolizer {
namespace search {

// Each engine file's registration (no static initialisers: this list is the one place).
void RegisterAnytimeEngine(Engines& engines);          // engine_anytime.cc
void RegisterBestFirstEngines(Engines& engines);       // engines_best_first.cc
void RegisterCustomHeuristicEngine(Engines& engines);  // engine_custom_heuristic.cc
void RegisterWidthEngines(Engines& engines);           // engines_width.cc

const Engines& EngineRegistry() {
  static const Engines* const engines = [] {
    auto* e = new Engines("engine");
    RegisterAnytimeEngine(*e);
    RegisterBestFirstEngines(*e);
    RegisterCustomHeuristicEngine(*e);
    RegisterWidthEngines(*e);
    return e;
  }();
  return *engines;
}

}  // namespace search

namespace {

absl::Status CheckTask(const TaskInfo& task) {
  const size_t words = task.words_per_state();
  if (task.initial.bits.size() != words) {
    return absl::InvalidArgumentError(absl::StrCat("initial state has ", task.initial.bits.size(),
                                                   " words; the atom space needs ", words));
  }
  for (const GoalLiteral& g : task.goal) {
    if (g.atom >= task.atoms.size()) {
      return absl::InvalidArgumentError(absl::StrCat("goal literal names atom ", g.atom,
                                                     " outside the atom space (", task.atoms.size(),
                                                     " atoms)"));
    }
  }
  // Bits past the last atom must be clear, or equal states would hash apart.
  if (const size_t tail = task.atoms.size() % 64;
      tail != 0 && words > 0 && (task.initial.bits[words - 1] >> tail) != 0) {
    return absl::InvalidArgumentError("initial state sets bits outside the atom space");
  }
  return absl::OkStatus();
}

}  // namespace

SearchControl LeavingTimeToAnswer(const SearchControl& control) {
  SearchControl search = control;
  if (!control.deadline.infinite()) {
    // The deadline itself still bounds every RPC the search makes.
    const absl::Duration left = control.deadline.Remaining();
    search.deadline = Deadline::In(left - std::min(left / 10, absl::Seconds(1)));
  }
  return search;
}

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
  for (const search::Engines::Entry& e : search::EngineRegistry().entries()) {
    out.push_back({e.name, e.doc, e.options});
  }
  return out;
}

absl::StatusOr<SearchResult> RunSearch(const std::string& name, const EngineOptions& options,
                                       const TaskInfo& task, SuccessorGenerator& successors,
                                       const SearchControl& control) {
  const search::Engines& engines = search::EngineRegistry();
  SYM_RETURN_IF_ERROR(engines.Get(name).status());
  SYM_RETURN_IF_ERROR(CheckTask(task));
  const search::EngineEnv env{task, successors, control};
  SYM_ASSIGN_OR_RETURN(std::unique_ptr<search::Engine> engine, engines.Create(name, options, env));
  return search::RunEngine(*engine, env);
}

}  // namespace symbolizer
