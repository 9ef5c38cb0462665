#include "client/eval/metrics.h"

namespace symbolizer::eval {

double MatchCounts::F1() const {
  if (tp == 0) return fp == 0 && fn == 0 ? 1.0 : 0.0;
  // 2PR / (P + R) with P = tp_predicted / (tp_predicted + fp), R = tp / (tp + fn), in integers so
  // that for sets (tp_predicted == tp) it rounds exactly as 2TP / (2TP + FP + FN).
  const int64_t numerator = 2 * tp_predicted * tp;
  const int64_t denominator = tp_predicted * (tp + fn) + tp * (tp_predicted + fp);
  return static_cast<double>(numerator) / static_cast<double>(denominator);
}

double MatchCounts::Precision() const {
  if (tp_predicted + fp == 0) return 1.0;
  return static_cast<double>(tp_predicted) / static_cast<double>(tp_predicted + fp);
}

double MatchCounts::Recall() const {
  if (tp + fn == 0) return 1.0;
  return static_cast<double>(tp) / static_cast<double>(tp + fn);
}

MatchCounts MatchAtoms(const std::vector<Atom>& predicted, const std::vector<Atom>& truth) {
  return Match(std::set<Atom>(predicted.begin(), predicted.end()),
               std::set<Atom>(truth.begin(), truth.end()));
}

MatchCounts MatchObjects(const std::vector<Object>& predicted, const std::vector<Object>& truth) {
  return Match(std::set<Object>(predicted.begin(), predicted.end()),
               std::set<Object>(truth.begin(), truth.end()));
}

MatchCounts MatchLists(const std::vector<std::string>& predicted,
                       const std::vector<std::string>& truth) {
  const std::set<std::string> predicted_set(predicted.begin(), predicted.end());
  const std::set<std::string> truth_set(truth.begin(), truth.end());
  MatchCounts c;
  for (const std::string& t : truth) ++(predicted_set.count(t) ? c.tp : c.fn);
  for (const std::string& p : predicted) ++(truth_set.count(p) ? c.tp_predicted : c.fp);
  return c;
}

void F1Accumulator::Add(const MatchCounts& c) {
  total_ += c;
  f1_sum_ += c.F1();
  ++samples_;
}

double F1Accumulator::Macro() const {
  return samples_ == 0 ? 0.0 : f1_sum_ / static_cast<double>(samples_);
}

}  // namespace symbolizer::eval
