// The stateless evaluators (goal count, blind, g, sums, larger-first) and a caller's batched
// StateEvaluator.
#include <algorithm>
#include <memory>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/search/evaluator.h"

namespace symbolizer::search {
namespace {

class GoalCount : public Evaluator {
 public:
  uint64_t Evaluate(const EvalState& s) override { return s.goal_count; }
};

class Blind : public Evaluator {
 public:
  uint64_t Evaluate(const EvalState&) override { return 0; }
};

class G : public Evaluator {
 public:
  uint64_t Evaluate(const EvalState& s) override { return s.g; }
};

class Sum : public Evaluator {
 public:
  explicit Sum(std::vector<std::pair<EvaluatorPtr, uint64_t>> terms) : terms_(std::move(terms)) {}
  uint64_t Evaluate(const EvalState& s) override {
    uint64_t v = 0;
    for (const auto& [e, weight] : terms_) v += weight * e->Evaluate(s);
    return v;
  }
  uint64_t Reevaluate(const EvalState& s) override {
    uint64_t v = 0;
    for (const auto& [e, weight] : terms_) v += weight * e->Reevaluate(s);
    return v;
  }

 private:
  std::vector<std::pair<EvaluatorPtr, uint64_t>> terms_;
};

class LargerFirst : public Evaluator {
 public:
  explicit LargerFirst(EvaluatorPtr e) : e_(std::move(e)) {}
  uint64_t Evaluate(const EvalState& s) override { return Flip(e_->Evaluate(s)); }
  uint64_t Reevaluate(const EvalState& s) override { return Flip(e_->Reevaluate(s)); }

 private:
  static uint64_t Flip(uint64_t v) { return kMaxKeyPart - std::min(v, kMaxKeyPart); }
  EvaluatorPtr e_;
};

class Caller : public Evaluator {
 public:
  explicit Caller(StateEvaluator* evaluator) : evaluator_(evaluator) {}
  uint64_t Evaluate(const EvalState&) override { return 0; }
  bool batched() const override { return true; }
  absl::Status EvaluateBatch(const TaskInfo& task, absl::Span<const StateView> states,
                             std::vector<uint64_t>& values) override {
    raw_.clear();
    if (absl::Status s = evaluator_->Evaluate(task, states, raw_); !s.ok()) return s;
    if (raw_.size() != states.size()) {
      return absl::InternalError(absl::StrCat("state evaluator returned ", raw_.size(),
                                              " values for ", states.size(), " states"));
    }
    values.clear();
    for (int64_t v : raw_) {
      if (v < 0) {
        return absl::InternalError(
            absl::StrCat("state evaluator returned a negative estimate (", v, ")"));
      }
      values.push_back(static_cast<uint64_t>(v));
    }
    return absl::OkStatus();
  }

 private:
  StateEvaluator* evaluator_;
  std::vector<int64_t> raw_;
};

}  // namespace

std::unique_ptr<Evaluator> GoalCountEvaluator() { return std::make_unique<GoalCount>(); }
std::unique_ptr<Evaluator> BlindEvaluator() { return std::make_unique<Blind>(); }
std::unique_ptr<Evaluator> GEvaluator() { return std::make_unique<G>(); }
std::unique_ptr<Evaluator> SumEvaluator(std::vector<std::pair<EvaluatorPtr, uint64_t>> terms) {
  return std::make_unique<Sum>(std::move(terms));
}
std::unique_ptr<Evaluator> LargerFirstEvaluator(EvaluatorPtr e) {
  return std::make_unique<LargerFirst>(std::move(e));
}
std::unique_ptr<Evaluator> CallerEvaluator(StateEvaluator* evaluator) {
  return std::make_unique<Caller>(evaluator);
}

void RegisterGoalCountHeuristics(Heuristics& heuristics) {
  using Made = absl::StatusOr<std::unique_ptr<Evaluator>>;
  heuristics.Add({"goalcount",
                  "unsatisfied goal literals (admissible when an action achieves at most one)",
                  {},
                  [](const Options&, const TaskInfo&) -> Made { return GoalCountEvaluator(); }});
  heuristics.Add({"blind",
                  "0 everywhere: A* becomes uniform-cost search, its plans optimal",
                  {},
                  [](const Options&, const TaskInfo&) -> Made { return BlindEvaluator(); }});
}

}  // namespace symbolizer::search
