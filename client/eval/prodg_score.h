// `eval prodg`: scores PDDL problem files produced by another system against ground-truth
// problem files (issue 7 item 4), so other pipelines (e.g. ViLaIn's published outputs) are
// compared on Symbolizer's footing. Items are read after PDDL normalisation (case folded,
// whitespace and comments ignored): objects as (name, type) with `object` for untyped names,
// positive init atoms, goal literals with their polarity. Micro F1 pools TP/FP/FN over all
// pairs; macro F1 is the mean per-pair F1. A generated problem also counts as "parsed" when the
// strict parser accepts it against the ground-truth domain, "plan found" when A* (goal count)
// with that domain solves it, and "plan valid on truth" when that plan, replayed by the lifted
// validator on the ground-truth problem, reaches the true goal.
#ifndef SYMBOLIZER_CLIENT_EVAL_PRODG_SCORE_H_
#define SYMBOLIZER_CLIENT_EVAL_PRODG_SCORE_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "client/eval/metrics.h"
#include "core/planner/simulator_port.h"
#include "core/search/search.h"
#include "core/task/atom.h"
#include "nlohmann/json.hpp"

namespace symbolizer::eval {

// The normalised items of a problem file.
struct ProblemItems {
  std::vector<Object> objects;  // sorted, unique
  std::vector<Atom> init;       // positive atoms, sorted, unique
  std::vector<Atom> goal;       // literals of the goal's conjunctions, sorted, unique
};

// Lenient reading, independent of any domain: only the s-expression must be well formed (an
// unknown predicate still yields its items). INVALID_ARGUMENT with a position for text that is
// not one balanced `(define (problem ...) ...)` list.
absl::StatusOr<ProblemItems> ExtractProblemItems(absl::string_view text);

struct ProdgPair {
  std::string generated;  // path
  std::string truth;      // path
};

// One `generated<TAB>truth` pair per line; blank lines and lines starting with '#' are skipped;
// relative paths are relative to `base_dir` (the pairs file's folder). INVALID_ARGUMENT naming
// the line for a line without exactly one tab.
absl::StatusOr<std::vector<ProdgPair>> ParsePairs(absl::string_view text,
                                                  const std::string& base_dir);

struct PairScore {
  ProdgPair pair;
  bool readable = false;  // the generated file could be read and read as an s-expression
  bool parsed = false;    // ... and the strict parser accepted it against the domain
  std::string error;      // why not (read, parse or plan), empty otherwise
  MatchCounts objects, init, goal;
  bool plan_found = false;
  SearchOutcome outcome = SearchOutcome::kUnsolvable;
  int plan_length = 0;
  int64_t expanded = 0;
  bool plan_valid_on_generated = false;
  bool plan_valid_on_truth = false;
  std::string truth_failure;  // the validator's reason when the plan fails on the truth
};

struct ProdgScore {
  std::vector<PairScore> pairs;
  F1Accumulator objects, init, goal;
  int parsed = 0;
  int plan_found = 0;
  int plan_valid_on_generated = 0;
  int plan_valid_on_truth = 0;

  double Fraction(int count) const {
    return pairs.empty() ? 0.0 : static_cast<double>(count) / static_cast<double>(pairs.size());
  }
};

struct ProdgOptions {
  std::string engine = "astar";  // A* with the goal-count heuristic, the paper's protocol
  EngineOptions engine_options;
  Budget budget;                 // per pair
  bool plan = true;              // false: F1 and parse rates only
};

// Scores every pair. The generated side may be missing or malformed (it counts as not parsed,
// with no items); the ground-truth side must read and parse (NOT_FOUND / INVALID_ARGUMENT naming
// the file otherwise), as must the domain. Plans are searched through `simulator` (world "pddl").
absl::StatusOr<ProdgScore> ScoreProdg(const std::string& domain_text,
                                      const std::vector<ProdgPair>& pairs,
                                      const ProdgOptions& options, SimulatorPort& simulator);

// The JSON report: the keys (objects_f1_micro, init_f1_micro, goal_f1_micro,
// objects_f1_macro, init_f1_macro, goal_f1_macro, parsed, plan_found, plan_valid_on_truth,
// pairs), plus plan_valid_on_generated, the pooled counts and a per-pair `details` array.
nlohmann::json ProdgScoreJson(const ProdgScore& score);
// A short text table of the same.
std::string ProdgScoreText(const ProdgScore& score);

}  // namespace symbolizer::eval

#endif  // SYMBOLIZER_CLIENT_EVAL_PRODG_SCORE_H_
