#include "client/eval/prodg_score.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "client/eval/replay.h"
#include "core/pddl/pddl.h"
#include "core/pddl/sexpr.h"
#include "core/pddl/validate.h"
#include "core/util/file_io.h"
#include "core/util/status_macros.h"

namespace symbolizer::eval {
namespace {

// `path` when absolute, else `base_dir`/`path`.
std::string ResolvePath(const std::string& base_dir, const std::string& path) {
  if (path.empty() || path[0] == '/' || base_dir.empty()) return path;
  return (std::filesystem::path(base_dir) / path).string();
}

using pddl::SExpr;

// (pred a b) with only names as arguments; nullopt for anything else.
std::optional<Atom> AtomOf(const SExpr& e) {
  if (!e.is_list || e.items.empty() || e.items[0].is_list) return std::nullopt;
  Atom atom;
  atom.predicate = e.items[0].word;
  if (atom.predicate.empty() || atom.predicate[0] == ':' || atom.predicate == "=") {
    return std::nullopt;
  }
  for (size_t i = 1; i < e.items.size(); ++i) {
    if (e.items[i].is_list) return std::nullopt;
    atom.args.push_back(e.items[i].word);
  }
  return atom;
}

bool IsConnective(const SExpr& e) {
  for (const char* w : {"and", "or", "not", "imply", "exists", "forall", "when"}) {
    if (e.HeadIs(w)) return true;
  }
  return false;
}

// Literals of the goal's (nested) conjunctions; disjunctions and quantifiers contribute nothing.
void CollectGoal(const SExpr& e, std::vector<Atom>& out) {
  if (e.HeadIs("and")) {
    for (size_t i = 1; i < e.items.size(); ++i) CollectGoal(e.items[i], out);
    return;
  }
  if (e.HeadIs("not")) {
    if (e.items.size() == 2 && !IsConnective(e.items[1])) {
      if (std::optional<Atom> a = AtomOf(e.items[1])) {
        a->negated = true;
        out.push_back(std::move(*a));
      }
    }
    return;
  }
  if (IsConnective(e)) return;
  if (std::optional<Atom> a = AtomOf(e)) out.push_back(std::move(*a));
}

// "a b - block c - robot d" (and `(either ...)` types, read as object).
std::vector<Object> TypedNames(const std::vector<SExpr>& items, size_t begin) {
  std::vector<Object> out;
  std::vector<std::string> pending;
  for (size_t i = begin; i < items.size(); ++i) {
    if (items[i].IsWord("-")) {
      std::string type(kRootType);
      if (i + 1 < items.size() && !items[i + 1].is_list) type = items[i + 1].word;
      for (std::string& name : pending) out.push_back(Object{std::move(name), type});
      pending.clear();
      ++i;
    } else if (!items[i].is_list) {
      pending.push_back(items[i].word);
    }
  }
  for (std::string& name : pending) out.push_back(Object{std::move(name), std::string(kRootType)});
  return out;
}

template <typename T>
void SortUnique(std::vector<T>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

struct Truth {
  pddl::Problem problem;
  ProblemItems items;
};

}  // namespace

absl::StatusOr<ProblemItems> ExtractProblemItems(absl::string_view text) {
  SYM_ASSIGN_OR_RETURN(SExpr root, pddl::ReadSExpr(text, "problem"));
  if (!root.HeadIs("define")) {
    return pddl::ErrorAt("problem", root.pos, "expected (define (problem ...) ...)");
  }
  ProblemItems items;
  for (size_t i = 1; i < root.items.size(); ++i) {
    const SExpr& section = root.items[i];
    if (section.HeadIs(":objects")) {
      std::vector<Object> objects = TypedNames(section.items, 1);
      items.objects.insert(items.objects.end(), objects.begin(), objects.end());
    } else if (section.HeadIs(":init")) {
      for (size_t j = 1; j < section.items.size(); ++j) {
        if (std::optional<Atom> a = AtomOf(section.items[j])) items.init.push_back(std::move(*a));
      }
    } else if (section.HeadIs(":goal")) {
      for (size_t j = 1; j < section.items.size(); ++j) CollectGoal(section.items[j], items.goal);
    }
  }
  SortUnique(items.objects);
  SortUnique(items.init);
  SortUnique(items.goal);
  return items;
}

absl::StatusOr<std::vector<ProdgPair>> ParsePairs(absl::string_view text,
                                                  const std::string& base_dir) {
  std::vector<ProdgPair> pairs;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    line = absl::StripSuffix(line, "\r");
    if (absl::StripAsciiWhitespace(line).empty() || absl::StartsWith(line, "#")) continue;
    std::vector<std::string> fields = absl::StrSplit(line, '\t');
    if (fields.size() != 2 || absl::StripAsciiWhitespace(fields[0]).empty() ||
        absl::StripAsciiWhitespace(fields[1]).empty()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "pairs line ", line_number, ": expected 'generated<TAB>truth', got \"", line, "\""));
    }
    pairs.push_back(
        ProdgPair{ResolvePath(base_dir, std::string(absl::StripAsciiWhitespace(fields[0]))),
                  ResolvePath(base_dir, std::string(absl::StripAsciiWhitespace(fields[1])))});
  }
  if (pairs.empty()) return absl::InvalidArgumentError("the pairs file lists no pairs");
  return pairs;
}

absl::StatusOr<ProdgScore> ScoreProdg(const std::string& domain_text,
                                      const std::vector<ProdgPair>& pairs,
                                      const ProdgOptions& options, SimulatorPort& simulator) {
  SYM_ASSIGN_OR_RETURN(pddl::Domain domain, pddl::ParseDomain(domain_text, "domain"));
  std::map<std::string, Truth> truths;  // by path: several generated files may share one truth
  ProdgScore score;
  for (const ProdgPair& pair : pairs) {
    auto it = truths.find(pair.truth);
    if (it == truths.end()) {
      SYM_ASSIGN_OR_RETURN(std::string text, ReadFile(pair.truth));
      absl::StatusOr<pddl::Problem> problem = pddl::ParseProblem(text, domain, pair.truth);
      if (!problem.ok()) {
        return absl::InvalidArgumentError(
            absl::StrCat("ground-truth problem: ", problem.status().message()));
      }
      SYM_ASSIGN_OR_RETURN(ProblemItems items, ExtractProblemItems(text));
      it = truths.emplace(pair.truth, Truth{std::move(*problem), std::move(items)}).first;
    }
    const Truth& truth = it->second;

    PairScore s;
    s.pair = pair;
    ProblemItems generated;
    absl::StatusOr<std::string> text = ReadFile(pair.generated);
    absl::StatusOr<pddl::Problem> problem = absl::UnknownError("not read");
    if (!text.ok()) {
      s.error = std::string(text.status().message());
    } else if (absl::StatusOr<ProblemItems> items = ExtractProblemItems(*text); !items.ok()) {
      s.error = std::string(items.status().message());
    } else {
      s.readable = true;
      generated = std::move(*items);
      problem = pddl::ParseProblem(*text, domain, "generated");
      s.parsed = problem.ok();
      if (!s.parsed) s.error = std::string(problem.status().message());
    }
    s.objects = MatchObjects(generated.objects, truth.items.objects);
    s.init = MatchAtoms(generated.init, truth.items.init);
    s.goal = MatchAtoms(generated.goal, truth.items.goal);
    score.objects.Add(s.objects);
    score.init.Add(s.init);
    score.goal.Add(s.goal);

    if (s.parsed && options.plan) {
      SearchControl control;
      control.budget = options.budget;
      const TaskSpec spec{"pddl", domain_text, *text, ""};
      absl::StatusOr<SearchRun> run =
          SearchTask(simulator, spec, options.engine, options.engine_options, control);
      if (!run.ok()) {
        s.error = absl::StrCat("no plan: ", run.status().message());
      } else {
        s.outcome = run->outcome;
        s.expanded = run->stats.expanded;
        s.plan_found = run->outcome == SearchOutcome::kSolved;
        if (s.plan_found) {
          s.plan_length = static_cast<int>(run->plan.size());
          s.plan_valid_on_generated = pddl::ValidatePlan(domain, *problem, run->plan).ok();
          absl::Status on_truth = pddl::ValidatePlan(domain, truth.problem, run->plan);
          s.plan_valid_on_truth = on_truth.ok();
          if (!on_truth.ok()) s.truth_failure = std::string(on_truth.message());
        }
      }
    }
    score.parsed += s.parsed;
    score.plan_found += s.plan_found;
    score.plan_valid_on_generated += s.plan_valid_on_generated;
    score.plan_valid_on_truth += s.plan_valid_on_truth;
    score.pairs.push_back(std::move(s));
  }
  return score;
}

namespace {

nlohmann::json CountsJson(const MatchCounts& c) {
  return {{"tp", c.tp}, {"fp", c.fp}, {"fn", c.fn}, {"f1", c.F1()}};
}

}  // namespace

nlohmann::json ProdgScoreJson(const ProdgScore& score) {
  nlohmann::json details = nlohmann::json::array();
  for (const PairScore& s : score.pairs) {
    details.push_back({{"generated", s.pair.generated},
                       {"truth", s.pair.truth},
                       {"parsed", s.parsed},
                       {"error", s.error},
                       {"objects", CountsJson(s.objects)},
                       {"init", CountsJson(s.init)},
                       {"goal", CountsJson(s.goal)},
                       {"plan_found", s.plan_found},
                       {"outcome", SearchOutcomeName(s.outcome)},
                       {"plan_length", s.plan_length},
                       {"expanded", s.expanded},
                       {"plan_valid_on_generated", s.plan_valid_on_generated},
                       {"plan_valid_on_truth", s.plan_valid_on_truth},
                       {"truth_failure", s.truth_failure}});
  }
  return {{"objects_f1_micro", score.objects.Micro()},
          {"init_f1_micro", score.init.Micro()},
          {"goal_f1_micro", score.goal.Micro()},
          {"objects_f1_macro", score.objects.Macro()},
          {"init_f1_macro", score.init.Macro()},
          {"goal_f1_macro", score.goal.Macro()},
          {"parsed", score.Fraction(score.parsed)},
          {"plan_found", score.Fraction(score.plan_found)},
          {"plan_valid_on_truth", score.Fraction(score.plan_valid_on_truth)},
          {"plan_valid_on_generated", score.Fraction(score.plan_valid_on_generated)},
          {"pairs", static_cast<int64_t>(score.pairs.size())},
          {"counts",
           {{"objects", CountsJson(score.objects.total())},
            {"init", CountsJson(score.init.total())},
            {"goal", CountsJson(score.goal.total())}}},
          {"details", details}};
}

std::string ProdgScoreText(const ProdgScore& score) {
  std::string out = absl::StrFormat("pairs: %d\n", score.pairs.size());
  absl::StrAppendFormat(&out, "%-8s %9s %9s %6s %6s %6s\n", "items", "micro F1", "macro F1", "TP",
                        "FP", "FN");
  const std::pair<const char*, const F1Accumulator*> rows[] = {
      {"objects", &score.objects}, {"init", &score.init}, {"goal", &score.goal}};
  for (const auto& [name, acc] : rows) {
    absl::StrAppendFormat(&out, "%-8s %9.4f %9.4f %6d %6d %6d\n", name, acc->Micro(), acc->Macro(),
                          acc->total().tp, acc->total().fp, acc->total().fn);
  }
  absl::StrAppendFormat(&out,
                        "parsed: %.4f  plan_found: %.4f  plan_valid_on_generated: %.4f  "
                        "plan_valid_on_truth: %.4f\n",
                        score.Fraction(score.parsed), score.Fraction(score.plan_found),
                        score.Fraction(score.plan_valid_on_generated),
                        score.Fraction(score.plan_valid_on_truth));
  for (const PairScore& s : score.pairs) {
    if (!s.error.empty()) absl::StrAppendFormat(&out, "  %s: %s\n", s.pair.generated, s.error);
    if (!s.truth_failure.empty()) {
      absl::StrAppendFormat(&out, "  %s: plan fails on the truth: %s\n", s.pair.generated,
                            s.truth_failure);
    }
  }
  return out;
}

}  // namespace symbolizer::eval
