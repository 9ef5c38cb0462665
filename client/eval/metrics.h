// Set-matching scores for the evaluation: true/false positives and negatives of a predicted set
// against a ground-truth set, F1 from them, and pooled (micro) versus per-sample (macro)
// averages. Used by `eval prodg` (objects, init atoms, goal literals) and by the planning suites
// (grounding F1 of the grounded initial state). Kept here because core/eval (sym_eval) does not
// carry a ProDG-style scorer; grounding metrics proper live there.
#ifndef SYMBOLIZER_CLIENT_EVAL_METRICS_H_
#define SYMBOLIZER_CLIENT_EVAL_METRICS_H_

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "core/task/atom.h"

namespace symbolizer::eval {

struct MatchCounts {
  int64_t tp = 0;  // truth items found among the predicted ones
  int64_t fp = 0;  // predicted items not in the truth
  int64_t fn = 0;  // truth items not predicted
  // Predicted items found in the truth: tp for sets; more when a predicted list repeats a
  // matched item (MatchLists, the ViLaIn protocol, counts every entry on both sides).
  int64_t tp_predicted = 0;

  MatchCounts& operator+=(const MatchCounts& o) {
    tp += o.tp;
    fp += o.fp;
    fn += o.fn;
    tp_predicted += o.tp_predicted;
    return *this;
  }
  // The harmonic mean of Precision and Recall, i.e. 2TP / (2TP + FP + FN) for sets; 1.0 when
  // both sides are empty (nothing to find, nothing claimed).
  double F1() const;
  double Precision() const;  // tp_predicted / (tp_predicted + FP); 1.0 when nothing was predicted
  double Recall() const;     // TP / (TP + FN); 1.0 when there was nothing to find
};

// Counts of `predicted` against `truth` (both sets: duplicates do not count twice).
template <typename T>
MatchCounts Match(const std::set<T>& predicted, const std::set<T>& truth) {
  MatchCounts c;
  for (const T& p : predicted) {
    if (truth.count(p)) {
      ++c.tp;
    } else {
      ++c.fp;
    }
  }
  c.fn = static_cast<int64_t>(truth.size()) - c.tp;
  c.tp_predicted = c.tp;
  return c;
}

// ViLaIn's list matching (scripts/evaluate.py, extended to precision as its README suggests):
// a truth entry counts as found when an equal string is anywhere in `predicted`, a predicted
// entry as matched when an equal string is anywhere in `truth`; entries are not de-duplicated,
// so a repeated entry counts once per occurrence on its side.
MatchCounts MatchLists(const std::vector<std::string>& predicted,
                       const std::vector<std::string>& truth);

MatchCounts MatchAtoms(const std::vector<Atom>& predicted, const std::vector<Atom>& truth);
MatchCounts MatchObjects(const std::vector<Object>& predicted, const std::vector<Object>& truth);

// Micro F1 pools the counts of every sample; macro F1 is the mean of the per-sample F1s.
class F1Accumulator {
 public:
  void Add(const MatchCounts& c);
  double Micro() const { return total_.F1(); }
  double Macro() const;  // 0 when no sample was added
  const MatchCounts& total() const { return total_; }
  int64_t samples() const { return samples_; }

 private:
  MatchCounts total_;
  double f1_sum_ = 0;
  int64_t samples_ = 0;
};

}  // namespace symbolizer::eval

#endif  // SYMBOLIZER_CLIENT_EVAL_METRICS_H_
