#include "client/eval/prodg_score.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "client/eval/paper_tables.h"
#include "client/eval/replay.h"
#include "core/pddl/pddl.h"
#include "core/pddl/sexpr.h"
#include "core/pddl/validate.h"
#include "core/util/file_io.h"
#include "core/util/status_macros.h"
#include "core/util/text.h"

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
  SectionItems sections;
};

// ---- ViLaIn's section reading (see ExtractVilainSections) ----

std::string EraseAll(std::string text, absl::string_view marker) {
  absl::StrReplaceAll({{marker, ""}}, &text);
  return text;
}

// The greedy match of `open.*close`: from the first `open` to the last `close` after it,
// `close` included; nullopt without one.
std::optional<std::string> Span(const std::string& text, const std::string& open,
                                const std::string& close) {
  const size_t begin = text.find(open);
  if (begin == std::string::npos) return std::nullopt;
  const size_t end = text.rfind(close);
  if (end == std::string::npos || end < begin + open.size()) return std::nullopt;
  return text.substr(begin, end + close.size() - begin);
}

// A section's text split at "(" and ")" into "(w1 w2 ...)" items, up to the ")" that closes it.
std::vector<std::string> SectionAtoms(std::string text) {
  absl::StrReplaceAll({{"(", " ( "}, {")", " ) "}}, &text);
  const std::string tokens(absl::StripAsciiWhitespace(CollapseWhitespace(text)));
  std::vector<std::string> atoms, words;
  int depth = 0;
  for (absl::string_view token : absl::StrSplit(tokens, ' ')) {
    if (token == "(") {
      ++depth;
    } else if (token == ")") {
      if (!words.empty()) atoms.push_back(absl::StrCat("(", absl::StrJoin(words, " "), ")"));
      words.clear();
      --depth;
    } else {
      words.emplace_back(token);
    }
    if (depth < 0) break;
  }
  return atoms;
}

std::vector<std::string> SectionObjects(const std::string& flat) {
  std::optional<std::string> span = Span(flat, "(:objects", "(:init");
  if (!span) return {};
  const std::string text = EraseAll(EraseAll(EraseAll(*span, "(:init"), "(:objects"), ")");
  std::vector<std::string> objects, names;
  bool type_next = false;
  // Split at single spaces: an erased ")" between two spaces leaves an empty name, as in ViLaIn.
  for (absl::string_view word : absl::StrSplit(absl::StripAsciiWhitespace(text), ' ')) {
    if (type_next) {
      for (const std::string& name : names) objects.push_back(absl::StrCat(name, " - ", word));
      names.clear();
      type_next = false;
    } else if (word == "-") {
      type_next = true;
    } else {
      names.emplace_back(word);
    }
  }
  objects.insert(objects.end(), names.begin(), names.end());
  return objects;
}

}  // namespace

SectionItems ExtractVilainSections(absl::string_view text) {
  const std::string flat = CollapseWhitespace(text);
  SectionItems items;
  items.objects = SectionObjects(flat);
  if (std::optional<std::string> init = Span(flat, "(:init", "(:goal")) {
    items.init = SectionAtoms(EraseAll(EraseAll(*init, "(:goal"), "(:init"));
  }
  if (const size_t goal = flat.find("(:goal"); goal != std::string::npos) {
    std::string text = EraseAll(flat.substr(goal), "(:goal");
    if (const size_t conjunction = text.find("(and"); conjunction != std::string::npos) {
      text.erase(conjunction, 4);
    }
    items.goal = SectionAtoms(std::move(text));
  }
  return items;
}

absl::string_view ProdgProtocolName(ProdgProtocol protocol) {
  return protocol == ProdgProtocol::kVilain ? "vilain" : "strict";
}

absl::StatusOr<ProdgProtocol> ParseProdgProtocol(absl::string_view name) {
  if (name == "strict") return ProdgProtocol::kStrict;
  if (name == "vilain") return ProdgProtocol::kVilain;
  return absl::InvalidArgumentError(
      absl::StrCat("--protocol must be strict or vilain, not '", name, "'"));
}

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

absl::StatusOr<std::vector<ProdgGroup>> ListVilainOutputs(const std::string& outputs_dir,
                                                          const std::string& truth_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(outputs_dir, ec)) {
    return absl::NotFoundError(absl::StrCat("--outputs: no folder ", outputs_dir));
  }
  auto sorted_folders = [](const fs::path& dir) {
    std::vector<fs::path> out;
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
      if (e.is_directory()) out.push_back(e.path());
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  std::vector<ProdgGroup> groups;
  for (const fs::path& domain_dir : sorted_folders(outputs_dir)) {
    const fs::path truth = fs::path(truth_dir) / domain_dir.filename();
    if (!fs::exists(truth / "domain.pddl", ec)) continue;
    for (const fs::path& step_dir : sorted_folders(domain_dir)) {
      // problemK.pddl, K = 1..N: a gap is a missing generation, scored as such.
      int last = 0;
      for (const fs::directory_entry& e : fs::directory_iterator(step_dir / "problems", ec)) {
        int k = 0;
        const std::string name = e.path().filename().string();
        absl::string_view stem = name;
        if (absl::ConsumePrefix(&stem, "problem") && absl::ConsumeSuffix(&stem, ".pddl") &&
            absl::SimpleAtoi(stem, &k)) {
          last = std::max(last, k);
        }
      }
      if (last == 0) continue;
      ProdgGroup group{domain_dir.filename().string(),
                       step_dir.filename().string(),
                       (truth / "domain.pddl").string(),
                       {}};
      for (int k = 1; k <= last; ++k) {
        const int truth_problem = (k - 1) / kVilainGenerationsPerProblem + 1;
        group.pairs.push_back(
            {(step_dir / "problems" / absl::StrCat("problem", k, ".pddl")).string(),
             (truth / "problems" / absl::StrCat("problem", truth_problem, ".pddl")).string()});
      }
      groups.push_back(std::move(group));
    }
  }
  if (groups.empty()) {
    return absl::NotFoundError(
        absl::StrCat("--outputs: no <domain>/<step>/problems/problemK.pddl under ", outputs_dir,
                     " for a domain folder of ", truth_dir));
  }
  return groups;
}

absl::StatusOr<ProdgScore> ScoreProdg(const std::string& domain_text,
                                      const std::vector<ProdgPair>& pairs,
                                      const ProdgOptions& options, SimulatorPort& simulator) {
  SYM_ASSIGN_OR_RETURN(pddl::Domain domain, pddl::ParseDomain(domain_text, "domain"));
  std::map<std::string, Truth> truths;  // by path: several generated files may share one truth
  ProdgScore score;
  score.protocol = options.protocol;
  const bool vilain = options.protocol == ProdgProtocol::kVilain;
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
      it = truths
               .emplace(pair.truth,
                        Truth{std::move(*problem), std::move(items), ExtractVilainSections(text)})
               .first;
    }
    const Truth& truth = it->second;

    PairScore s;
    s.pair = pair;
    ProblemItems generated;
    SectionItems sections;
    absl::StatusOr<std::string> text = ReadFile(pair.generated);
    absl::StatusOr<pddl::Problem> problem = absl::UnknownError("not read");
    if (!text.ok()) {
      s.error = std::string(text.status().message());
    } else {
      // ViLaIn's sections read from any text; `parsed` is the strict parser's verdict either way.
      if (vilain) sections = ExtractVilainSections(*text);
      absl::StatusOr<ProblemItems> items = ExtractProblemItems(*text);
      s.readable = vilain || items.ok();
      if (!items.ok()) {
        s.error = std::string(items.status().message());
      } else {
        generated = std::move(*items);
        problem = pddl::ParseProblem(*text, domain, "generated");
        s.parsed = problem.ok();
        if (!s.parsed) s.error = std::string(problem.status().message());
      }
    }
    if (vilain) {
      s.objects = MatchLists(sections.objects, truth.sections.objects);
      s.init = MatchLists(sections.init, truth.sections.init);
      s.goal = MatchLists(sections.goal, truth.sections.goal);
    } else {
      s.objects = MatchObjects(generated.objects, truth.items.objects);
      s.init = MatchAtoms(generated.init, truth.items.init);
      s.goal = MatchAtoms(generated.goal, truth.items.goal);
    }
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
  return {{"tp", c.tp},
          {"fp", c.fp},
          {"fn", c.fn},
          {"tp_predicted", c.tp_predicted},
          {"precision", c.Precision()},
          {"recall", c.Recall()},
          {"f1", c.F1()}};
}

// The item scores: protocol, micro and macro F1 per part, pooled counts.
nlohmann::json ItemsJson(const ProdgScore& score) {
  return {{"protocol", std::string(ProdgProtocolName(score.protocol))},
          {"objects_f1_micro", score.objects.Micro()},
          {"init_f1_micro", score.init.Micro()},
          {"goal_f1_micro", score.goal.Micro()},
          {"objects_f1_macro", score.objects.Macro()},
          {"init_f1_macro", score.init.Macro()},
          {"goal_f1_macro", score.goal.Macro()},
          {"counts",
           {{"objects", CountsJson(score.objects.total())},
            {"init", CountsJson(score.init.total())},
            {"goal", CountsJson(score.goal.total())}}}};
}

}  // namespace

nlohmann::json ProdgScoreJson(const ProdgScore& score) {
  nlohmann::json details = nlohmann::json::array();
  for (const PairScore& s : score.pairs) {
    details.push_back({{"generated", s.pair.generated},
                       {"truth", s.pair.truth},
                       {"readable", s.readable},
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
  nlohmann::json j = ItemsJson(score);
  j["parsed"] = score.Fraction(score.parsed);
  j["plan_found"] = score.Fraction(score.plan_found);
  j["plan_valid_on_truth"] = score.Fraction(score.plan_valid_on_truth);
  j["plan_valid_on_generated"] = score.Fraction(score.plan_valid_on_generated);
  j["pairs"] = static_cast<int64_t>(score.pairs.size());
  j["details"] = std::move(details);
  return j;
}

std::string ProdgScoreText(const ProdgScore& score) {
  std::string out = absl::StrFormat("pairs: %d  protocol: %s\n", score.pairs.size(),
                                    ProdgProtocolName(score.protocol));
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

namespace {

// Tables 1-3 of the paper report F1 (ours: micro over all generated files of the cell); Table 4
// planning success in percent (ours: a plan found by our A* with the ground-truth domain on the
// generated problem that the validator accepts on the ground-truth problem).
constexpr int kF1Tables[] = {1, 2, 3};
constexpr int kPlanTable = 4;

const F1Accumulator& Part(const ProdgScore& score, int table) {
  return table == 1 ? score.objects : table == 2 ? score.init : score.goal;
}

std::string PaperFigure(const ProdgGroup& group, int table) {
  const std::string column = PaperColumnOf(group, table);
  const PaperCell* cell =
      column.empty() ? nullptr : PaperTables::Embedded().Find(table, PaperRowOf(group), column);
  return cell == nullptr || !cell->reported() ? "not in the paper" : cell->figure;
}

}  // namespace

std::string PaperRowOf(const ProdgGroup& group) { return ProdgPaperRow(group.domain); }

std::string PaperColumnOf(const ProdgGroup& group, int table) {
  if (group.step == "plain") return "ViLaIn GPT-4†, no retry";
  if (group.step == "refine_twice") {
    return table == kPlanTable ? "ViLaIn GPT-4†, 2 retries" : "ViLaIn GPT-4†, two retries";
  }
  return "";
}

std::string ProdgGroupsMarkdown(const std::vector<ProdgGroupScore>& groups) {
  if (groups.empty()) return "";
  const ProdgProtocol protocol = groups.front().score.protocol;
  std::string out = absl::StrCat(
      "# ProDG scores of generated problems (ViLaIn layout), protocol ",
      ProdgProtocolName(protocol),
      "\n\n## Per domain and step: strict and vilain side by side\n\n"
      "Micro F1 over the cell's generated files. strict: the file is read as one balanced "
      "`(define ...)`, case folded; vilain: ViLaIn's section rules (docs/eval.md). paper: the "
      "ViLaIn GPT-4† column of Tables 1-3 (no retry = plain, two retries = refine_twice).\n\n"
      "Plans (the same under both protocols): valid on the generated problem, and on the "
      "ground-truth problem beside the paper's Table 4 figure (%).\n\n"
      "| domain | step | pairs | parsed | objects strict | objects vilain | objects paper | init "
      "strict | init vilain | init paper | goal strict | goal vilain | goal paper | plan valid on "
      "generated | plan valid on truth | plan paper |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const ProdgGroupScore& g : groups) {
    absl::StrAppendFormat(&out, "| %s | %s | %d | %.3f", g.group.domain, g.group.step,
                          g.score.pairs.size(), g.score.Fraction(g.score.parsed));
    for (int table : kF1Tables) {
      absl::StrAppendFormat(
          &out, " | %.3f | %.3f | %s", Part(g.Of(ProdgProtocol::kStrict), table).Micro(),
          Part(g.Of(ProdgProtocol::kVilain), table).Micro(), PaperFigure(g.group, table));
    }
    absl::StrAppendFormat(
        &out, " | %.3f | %.3f | %s |\n", g.score.Fraction(g.score.plan_valid_on_generated),
        g.score.Fraction(g.score.plan_valid_on_truth), PaperFigure(g.group, kPlanTable));
  }

  const char* const kTitles[] = {
      "", "Table 1 shape: object grounding, F1",
      "Table 2 shape: predicate (initial state) grounding, F1", "Table 3 shape: goal grounding, F1",
      "Table 4 shape: planning success (%) with the ground-truth domain"};
  std::vector<std::string> rows;
  for (const ProdgGroupScore& g : groups) {
    const std::string row = PaperRowOf(g.group);
    if (std::find(rows.begin(), rows.end(), row) == rows.end()) rows.push_back(row);
  }
  for (int table : {1, 2, 3, kPlanTable}) {
    std::vector<PaperRow> paper_rows;
    for (const std::string& row : rows) {
      PaperRow r{row, {}, {}};
      for (const ProdgGroupScore& g : groups) {
        const std::string column = PaperColumnOf(g.group, table);
        if (PaperRowOf(g.group) != row || column.empty()) continue;
        r.ours[column] =
            table == kPlanTable
                ? absl::StrFormat("%.1f", 100 * g.score.Fraction(g.score.plan_valid_on_truth))
                : absl::StrFormat("%.3f", Part(g.score, table).Micro());
      }
      paper_rows.push_back(std::move(r));
    }
    absl::StrAppend(&out, "\n## ", kTitles[table], " (paper Table ", table, ")\n\n");
    if (table == kPlanTable) {
      absl::StrAppend(&out,
                      "Ours: a plan found by A* (goal count) on the generated problem with the "
                      "ground-truth domain that the validator accepts on the ground-truth problem "
                      "(ViLaIn planned with Fast Downward).\n\n");
    } else {
      absl::StrAppend(&out, "Ours: protocol ", ProdgProtocolName(protocol), ", micro F1.\n\n");
    }
    absl::StrAppend(&out, PaperTables::Embedded().Markdown(table, {}, paper_rows));
  }
  absl::StrAppend(&out,
                  "\nCells read `ours / paper`; `n/r (hosted VLM)`: the paper's figure needs a "
                  "hosted VLM, not reproducible here. The paper's figures: "
                  "client/eval/data/paper_tables.tsv (from the paper's Tables 1-4).\n");
  return out;
}

nlohmann::json ProdgGroupsJson(const std::vector<ProdgGroupScore>& groups) {
  nlohmann::json out = nlohmann::json::array();
  for (const ProdgGroupScore& g : groups) {
    nlohmann::json j = ProdgScoreJson(g.score);
    j["domain"] = g.group.domain;
    j["step"] = g.group.step;
    j["paper_row"] = PaperRowOf(g.group);
    nlohmann::json paper = nlohmann::json::object();
    for (int table : {1, 2, 3, kPlanTable}) {
      paper[absl::StrCat("table", table)] = {{"column", PaperColumnOf(g.group, table)},
                                             {"figure", PaperFigure(g.group, table)}};
    }
    j["paper"] = std::move(paper);
    j["other_protocol"] = ItemsJson(g.other);
    out.push_back(std::move(j));
  }
  const ProdgProtocol protocol =
      groups.empty() ? ProdgProtocol::kStrict : groups.front().score.protocol;
  return {{"protocol", std::string(ProdgProtocolName(protocol))}, {"groups", std::move(out)}};
}

}  // namespace symbolizer::eval
