// Grounding evaluation metrics: per-instance precision / recall / F1 of objects, atoms and goal
// literals, in a strict and in the paper's lenient variant (REFERENCE.md §5.1), macro-averaged
// per domain, rendered as a markdown table and as JSON.
//
// Strict: exact names (case-sensitive), object types, argument order and negation.
// Lenient (the reference's): names and types compared lower-cased; a ground-truth atom that was
// not predicted still counts as recalled when some permutation of its arguments was predicted
// (same predicate and negation), while that permuted prediction stays a false positive. This
// inflates recall for asymmetric predicates such as `on`, so both are reported side by side.
// Both treat items as sets (duplicates ignored); an empty ground truth scores 1 for an empty
// prediction and 0 otherwise.
#ifndef SYMBOLIZER_CORE_EVAL_GROUNDING_METRICS_H_
#define SYMBOLIZER_CORE_EVAL_GROUNDING_METRICS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/task/atom.h"
#include "nlohmann/json.hpp"

namespace symbolizer::eval {

enum class Matching { kStrict, kLenient };

struct Prf {
  int64_t true_positives = 0;
  int64_t predicted = 0;  // distinct predicted items
  int64_t truth = 0;      // distinct ground-truth items
  int64_t recalled = 0;   // truth items counted as found (lenient: with permutations)
  double precision = 0;
  double recall = 0;
  double f1 = 0;
};

Prf ScoreObjects(const std::vector<Object>& predicted, const std::vector<Object>& truth,
                 Matching matching);
// Atoms or goal literals (negation is part of the item).
Prf ScoreAtoms(const std::vector<Atom>& predicted, const std::vector<Atom>& truth,
               Matching matching);

// One grounded instance next to its ground truth.
struct GroundingSample {
  std::string domain;
  std::string instance;
  std::vector<Object> objects, truth_objects;
  std::vector<Atom> atoms, truth_atoms;
  bool has_goal = false;  // goal grounded (and scored) for this instance
  std::vector<Atom> goal, truth_goal;
};

struct InstanceScore {
  std::string domain;
  std::string instance;
  Prf objects, atoms, goal;                          // strict
  Prf objects_lenient, atoms_lenient, goal_lenient;  // lenient
  bool has_goal = false;
};
InstanceScore ScoreSample(const GroundingSample& sample);

// Macro means (over instances) of precision, recall and F1, per domain and overall.
struct MeanPrf {
  double precision = 0, recall = 0, f1 = 0;
  int64_t count = 0;  // instances averaged
};
struct DomainSummary {
  std::string domain;  // "all" for the overall row
  int64_t instances = 0;
  MeanPrf objects, atoms, goal;
  MeanPrf objects_lenient, atoms_lenient, goal_lenient;
};
// One row per domain (sorted by name), then "all".
std::vector<DomainSummary> SummarizeByDomain(const std::vector<InstanceScore>& scores);

// | domain | n | objects F1 | atoms F1 | goal F1 | ... strict and lenient columns.
std::string GroundingMarkdownTable(const std::vector<DomainSummary>& summaries);
// {"domains": [...summaries...], "instances": [...per-instance scores...]}
nlohmann::json GroundingReportJson(const std::vector<DomainSummary>& summaries,
                                   const std::vector<InstanceScore>& scores);

}  // namespace symbolizer::eval

#endif  // SYMBOLIZER_CORE_EVAL_GROUNDING_METRICS_H_
