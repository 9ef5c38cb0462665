// `eval prodg`: scores PDDL problem files produced by another system against ground-truth
// problem files (issue 7 item 4), so other pipelines (e.g. ViLaIn's published outputs) are
// compared on Symbolizer's footing. Items are read after PDDL normalisation (case folded,
// whitespace and comments ignored): objects as (name, type) with `object` for untyped names,
// positive init atoms, goal literals with their polarity. Micro F1 pools TP/FP/FN over all
// pairs; macro F1 is the mean per-pair F1. A generated problem also counts as "parsed" when the
// strict parser accepts it against the ground-truth domain, "plan found" when A* (goal count)
// with that domain solves it, and "plan valid on truth" when that plan, replayed by the lifted
// validator on the ground-truth problem, reaches the true goal.
//
// Two protocols score the items (issue 16): `strict` (the default) reads the file as one balanced
// `(define ...)` and folds case, so a malformed file scores nothing; `vilain` reproduces the
// rules behind ViLaIn's reported figures: the :objects, :init and :goal sections are cut out of
// the whitespace-collapsed text by position, whatever the file's structure, and compared as
// case-sensitive strings (ExtractVilainSections, MatchLists).
#ifndef SYMBOLIZER_CLIENT_EVAL_PRODG_SCORE_H_
#define SYMBOLIZER_CLIENT_EVAL_PRODG_SCORE_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "client/eval/metrics.h"
#include "core/search/search.h"
#include "core/successor/simulator_port.h"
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

// The items as ViLaIn's scripts/evaluate.py reads them, from the text with every whitespace run
// collapsed to one space:
// - objects: the text from the first "(:objects" to the last "(:init", without those two
//   markers and without every ")", split at single spaces; "name - type" per typed name, the
//   bare name for names after the last type;
// - init: the text from the first "(:init" to the last "(:goal", without those markers;
// - goal: the text from the first "(:goal" to the end, without that marker and without the first
//   "(and";
// init and goal are then split into "(", ")" and words: a ")" closes the words read since the
//   last parenthesis into one "(w1 w2 ...)" item (so "(not (on a b))" reads "(not on a b)"), and
//   reading stops at the ")" that closes the section.
// A section whose markers are missing reads empty. Never fails.
struct SectionItems {
  std::vector<std::string> objects, init, goal;  // in file order, duplicates kept
};
SectionItems ExtractVilainSections(absl::string_view text);

enum class ProdgProtocol { kStrict, kVilain };
absl::string_view ProdgProtocolName(ProdgProtocol protocol);
// "strict" or "vilain"; INVALID_ARGUMENT otherwise.
absl::StatusOr<ProdgProtocol> ParseProdgProtocol(absl::string_view name);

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
  bool readable = false;  // the generated file was read (strict: and read as an s-expression)
  bool parsed = false;    // ... and the strict parser accepted it against the domain
  std::string error;      // why not (read, parse or plan), empty otherwise
  MatchCounts objects, init, goal;  // under ProdgOptions::protocol
  bool plan_found = false;
  SearchOutcome outcome = SearchOutcome::kUnsolvable;
  int plan_length = 0;
  int64_t expanded = 0;
  bool plan_valid_on_generated = false;
  bool plan_valid_on_truth = false;
  std::string truth_failure;  // the validator's reason when the plan fails on the truth
};

struct ProdgScore {
  ProdgProtocol protocol = ProdgProtocol::kStrict;  // the one that scored the items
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
  ProdgProtocol protocol = ProdgProtocol::kStrict;
  std::string engine = "astar";  // A* with the goal-count heuristic, the paper's protocol
  EngineOptions engine_options;
  Budget budget;     // per pair
  bool plan = true;  // false: F1 and parse rates only
};

// Scores every pair under `options.protocol`. The generated side may be missing or malformed (it
// counts as not parsed, with no items); the ground-truth side must read and parse (NOT_FOUND /
// INVALID_ARGUMENT naming the file otherwise), as must the domain. Plans are searched through
// `simulator` (world "pddl").
absl::StatusOr<ProdgScore> ScoreProdg(const std::string& domain_text,
                                      const std::vector<ProdgPair>& pairs,
                                      const ProdgOptions& options, SimulatorPort& simulator);

// ViLaIn's results layout: <outputs>/<domain>/<step>/problems/problemK.pddl, K = 1..N, the
// generated problems of ProDG <truth>/<domain>/problems/problem((K-1)/10+1).pddl (ten
// generations per ground-truth problem). One group per domain and step that has a problems
// folder and a ground-truth domain folder, in name order (plain, refine_once, refine_twice).
struct ProdgGroup {
  std::string domain;       // blocksworld | cooking | hanoi
  std::string step;         // plain | refine_once | refine_twice
  std::string domain_path;  // <truth>/<domain>/domain.pddl
  std::vector<ProdgPair> pairs;
};
inline constexpr int kVilainGenerationsPerProblem = 10;
// `truth_dir` holds the ProDG domain folders. NOT_FOUND when `outputs_dir` has no group.
absl::StatusOr<std::vector<ProdgGroup>> ListVilainOutputs(const std::string& outputs_dir,
                                                          const std::string& truth_dir);

// The JSON report: the keys (objects_f1_micro, init_f1_micro, goal_f1_micro,
// objects_f1_macro, init_f1_macro, goal_f1_macro, parsed, plan_found, plan_valid_on_truth,
// pairs), plus `protocol`, plan_valid_on_generated, the pooled counts and per-pair `details`.
nlohmann::json ProdgScoreJson(const ProdgScore& score);
// A short text table of the same.
std::string ProdgScoreText(const ProdgScore& score);

// A ViLaIn group scored under both protocols: `score` under the chosen one (with plans), `other`
// under the other one (items only; plans do not depend on the protocol).
struct ProdgGroupScore {
  ProdgGroup group;
  ProdgScore score, other;
  const ProdgScore& Of(ProdgProtocol p) const { return score.protocol == p ? score : other; }
};
// The paper's row and column for a group ("ProDG Hanoi"; "ViLaIn GPT-4†, two retries" in
// Tables 1-3, "ViLaIn GPT-4†, 2 retries" in Table 4); the column is empty for a step the paper
// does not report (refine_once).
std::string PaperRowOf(const ProdgGroup& group);
std::string PaperColumnOf(const ProdgGroup& group, int table);
// The groups as markdown: one line per domain and step with both protocols side by side and the
// paper's ViLaIn GPT-4 figures, then Tables 1-4 in the paper's shape (ours under the chosen
// protocol beside every paper column, hosted-VLM cells marked as not reproducible here).
std::string ProdgGroupsMarkdown(const std::vector<ProdgGroupScore>& groups);
// {"protocol", "groups": [{domain, step, paper_row, paper_columns, <ProdgScoreJson of score>,
// "other_protocol": {protocol, *_f1_micro, *_f1_macro, counts}}]}.
nlohmann::json ProdgGroupsJson(const std::vector<ProdgGroupScore>& groups);

}  // namespace symbolizer::eval

#endif  // SYMBOLIZER_CLIENT_EVAL_PRODG_SCORE_H_
