#include "client/eval/metrics.h"

namespace symbolizer::eval {

double MatchCounts::F1() const {
  const int64_t denominator = 2 * tp + fp + fn;
  if (denominator == 0) return 1.0;
  return 2.0 * static_cast<double>(tp) / static_cast<double>(denominator);
}

double MatchCounts::Precision() const {
  if (tp + fp == 0) return 1.0;
  return static_cast<double>(tp) / static_cast<double>(tp + fp);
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

void F1Accumulator::Add(const MatchCounts& c) {
  total_ += c;
  f1_sum_ += c.F1();
  ++samples_;
}

double F1Accumulator::Macro() const {
  return samples_ == 0 ? 0.0 : f1_sum_ / static_cast<double>(samples_);
}

}  // namespace symbolizer::eval
