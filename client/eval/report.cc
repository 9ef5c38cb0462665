#include "client/eval/report.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <thread>

#include "absl/base/config.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/eval/paper_tables.h"
#include "client/eval/plot.h"
#include "core/util/file_io.h"
#include "core/util/status_macros.h"
#include "opencv2/core/version.hpp"

#ifndef SYMBOLIZER_VERSION
#define SYMBOLIZER_VERSION "unknown"
#endif
#ifndef SYMBOLIZER_GIT_COMMIT
#define SYMBOLIZER_GIT_COMMIT "unknown"
#endif

namespace symbolizer::eval {
namespace {

std::string Pct(int k, int n) {
  if (n == 0) return "n/a";
  return absl::StrFormat("%.2f (%d/%d)", static_cast<double>(k) / n, k, n);
}

std::string Header(const RunInfo& info) {
  std::string out;
  absl::StrAppend(&out, "Command: `", info.command, "`\n\n");
  absl::StrAppend(&out, "Configuration: `", info.configuration.dump(), "`\n\n");
  absl::StrAppend(&out, "Versions: `", Versions().dump(), "`\n\n");
  absl::StrAppendFormat(&out, "Wall time: %.1f s\n\n", info.wall_seconds);
  return out;
}

const Summary* Find(const std::vector<Summary>& v, const std::string& key) {
  for (const Summary& s : v) {
    if (s.key == key) return &s;
  }
  return nullptr;
}

std::string SuccessCell(const std::vector<Summary>& groups, const std::string& key) {
  const Summary* s = Find(groups, key);
  return s == nullptr ? "not run" : Pct(s->successes, s->instances);
}

}  // namespace

nlohmann::json Versions() {
  return {
      {"symbolizer", SYMBOLIZER_VERSION},
      {"git_commit", SYMBOLIZER_GIT_COMMIT},
      {"compiler", __VERSION__},
      {"opencv", CV_VERSION},
#ifdef ABSL_LTS_RELEASE_VERSION
      {"abseil", ABSL_LTS_RELEASE_VERSION},
#endif
      {"nlohmann_json", absl::StrCat(NLOHMANN_JSON_VERSION_MAJOR, ".", NLOHMANN_JSON_VERSION_MINOR,
                                     ".", NLOHMANN_JSON_VERSION_PATCH)},
      {"hardware_threads", std::thread::hardware_concurrency()}};
}

nlohmann::json ResultJson(const InstanceResult& r) {
  return {{"suite", r.suite},
          {"group", r.group},
          {"name", r.name},
          {"world", r.world},
          {"engine", r.engine},
          {"method", r.method},
          {"size", r.size},
          {"noise_rate", r.noise_rate},
          {"error", r.error},
          {"outcome", SearchOutcomeName(r.outcome)},
          {"valid_on_generated", r.valid_on_generated},
          {"success", r.success},
          {"failure", r.failure},
          {"plan_length", r.plan_length},
          {"expanded", r.stats.expanded},
          {"generated", r.stats.generated},
          {"search_seconds", r.stats.search_seconds},
          {"total_seconds", r.total_seconds},
          {"vlm_calls", r.usage.vlm_calls},
          {"vlm_cache_hits", r.usage.cache_hits},
          {"objects_f1", r.objects.F1()},
          {"atoms_f1", r.atoms.F1()},
          {"goal_f1", r.goal.F1()}};
}

// The results of one method (symbolizer, vlm-plan, vlm-heuristic).
std::vector<InstanceResult> OfMethod(const std::vector<InstanceResult>& results,
                                     const std::string& method) {
  std::vector<InstanceResult> out;
  for (const InstanceResult& r : results) {
    if (r.method == method) out.push_back(r);
  }
  return out;
}

std::string PlanningMarkdown(const std::vector<InstanceResult>& results, const RunInfo& info) {
  std::vector<std::string> methods;
  for (const InstanceResult& r : results) {
    if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) {
      methods.push_back(r.method);
    }
  }
  const std::vector<Summary> groups = Summarize(OfMethod(results, "symbolizer"), GroupKey);
  const std::vector<Summary> plan_groups = Summarize(OfMethod(results, "vlm-plan"), GroupKey);
  const std::vector<Summary> heuristic_groups =
      Summarize(OfMethod(results, "vlm-heuristic"), GroupKey);
  std::string out = "# Symbolizer planning evaluation\n\n";
  absl::StrAppend(&out, Header(info));

  absl::StrAppend(
      &out, "## All suites\n\n",
      "Success: the plan, replayed in the world from the true initial state, reaches "
      "the true goal. Plan length over successes; time is the whole pipeline "
      "(grounding, compilation, search, replay) per instance.\n\n",
      "| suite | instances | success rate | valid on grounded problem | mean plan length "
      "| mean time (s) | mean search (s) | mean expansions | VLM calls | grounding F1 "
      "(atoms) | errors |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  // Baseline rows are labelled "suite / method".
  for (const std::string& method : methods) {
    for (const Summary& s : Summarize(OfMethod(results, method), SuiteKey)) {
      const std::string label = method == "symbolizer" ? s.key : absl::StrCat(s.key, " / ", method);
      // Direct planning grounds nothing and has no grounded problem to validate on.
      const bool grounded = method != "vlm-plan";
      absl::StrAppendFormat(
          &out, "| %s | %d | %s | %s | %.2f | %.3f | %.3f | %.1f | %d | %s | %d |\n", label,
          s.instances, Pct(s.successes, s.instances),
          grounded ? Pct(s.valid_on_generated, s.instances) : "n/a", s.mean_plan_length,
          s.mean_seconds, s.mean_search_seconds, s.mean_expanded, s.vlm_calls,
          grounded ? absl::StrFormat("%.3f", s.atoms_f1) : "n/a", s.errors);
    }
  }

  // The paper-shaped tables: this run's columns first, then every column of the paper's table
  // as "ours / paper" (this run reproduces none of them: they need hosted VLMs).
  const PaperTables& paper = PaperTables::Embedded();
  absl::StrAppend(&out,
                  "\n## Table 4 shape: planning with the ground-truth action model (success)\n\n"
                  "ProDG: image + instruction -> grounded problem -> A* (goal count) with the "
                  "ground-truth domain -> validated. This run's cells are fractions; the paper's "
                  "are percentages. The ViLaIn GPT-4† columns are scored from ViLaIn's published "
                  "outputs by `eval prodg --outputs`.\n\n");
  std::vector<PaperRow> rows;
  for (const char* g : {"ProDG Blocks", "ProDG Cooking", "ProDG Hanoi", "PDDLGym Blocks",
                        "PDDLGym Hanoi", "PyBullet Blocks", "PyBullet Hanoi"}) {
    const Summary* s = Find(groups, g);
    rows.push_back({g,
                    {s == nullptr ? "not run" : Pct(s->valid_on_generated, s->instances),
                     s == nullptr ? "not run" : Pct(s->successes, s->instances)},
                    {}});
  }
  absl::StrAppend(&out, paper.Markdown(4,
                                       {"this run: valid for the generated problem",
                                        "this run: valid for the ground-truth problem"},
                                       rows));

  absl::StrAppend(
      &out,
      "\n## Table 5 shape: planning without an action model (success)\n\n"
      "The simulator is the only transition model. Baselines (`--baseline`): direct "
      "VLM planning (one structured-output call answers the whole plan) and a VLM "
      "heuristic (the model scores states inside gbfs-custom); every plan is judged "
      "by replay in the true world. The paper's columns used Gemini 3.1 Flash Lite.\n\n");
  rows.clear();
  // Our group -> the paper's row.
  for (const auto& [g, paper_row] : std::vector<std::pair<const char*, const char*>>{
           {"PDDLGym Blocks", "PDDLGym Blocksworld"},
           {"PDDLGym Hanoi", "PDDLGym Hanoi"},
           {"PDDLGym Hanoi Color", "PDDLGym Hanoi Color"},
           {"PyBullet Blocks", "PyBullet Blocks"},
           {"PyBullet Hanoi", "PyBullet Hanoi"},
           {"Kitchen", "Kitchen"}}) {
    rows.push_back(
        {paper_row,
         {SuccessCell(groups, g), SuccessCell(plan_groups, g), SuccessCell(heuristic_groups, g)},
         {}});
  }
  absl::StrAppend(&out, paper.Markdown(5,
                                       {"this run: Symbolizer", "this run: direct VLM planning",
                                        "this run: VLM heuristic"},
                                       rows));

  absl::StrAppend(&out,
                  "\n## Table 6 shape: ViPlan (success by split)\n\n"
                  "A split runs when --data holds its folder (the development data has only the "
                  "simple splits).\n\n");
  rows.clear();
  for (const char* benchmark : {"Blocksworld", "Household"}) {
    for (const char* split : {"simple", "medium", "hard"}) {
      const std::string cell =
          SuccessCell(groups, absl::StrCat("ViPlan ", benchmark, " (", split, ")"));
      std::string name = split;
      name[0] = static_cast<char>(std::toupper(name[0]));
      rows.push_back({absl::StrCat(benchmark, " ", name), {cell}, {}});
    }
  }
  absl::StrAppend(&out, paper.Markdown(6, {"this run: Symbolizer"}, rows));
  absl::StrAppend(&out,
                  "\nPaper cells read `ours / paper` (client/eval/data/paper_tables.tsv, cited by "
                  "table, row and column); `n/r (hosted VLM)`: the paper's figure needs a hosted "
                  "VLM, not reproducible here.\n");

  std::string failures;
  for (const InstanceResult& r : results) {
    if (r.success) continue;
    absl::StrAppend(&failures, "- ", r.suite, " ", r.name,
                    r.method == "symbolizer" ? "" : absl::StrCat(" [", r.method, "]"), " (noise ",
                    r.noise_rate,
                    "): ", r.error.empty() ? r.failure : absl::StrCat("error: ", r.error), "\n");
  }
  absl::StrAppend(&out, "\n## Failures\n\n", failures.empty() ? "None.\n" : failures);
  return out;
}

std::string GroundingPaperMarkdown(const std::vector<DomainSummary>& summaries) {
  const PaperTables& paper = PaperTables::Embedded();
  std::string out;
  const char* const titles[] = {"Table 1 shape: object grounding, F1",
                                "Table 2 shape: predicate (initial state) grounding, F1",
                                "Table 3 shape: goal grounding, F1"};
  for (int table = 1; table <= 3; ++table) {
    std::vector<PaperRow> rows;
    for (const DomainSummary& d : summaries) {
      if (d.domain == "all") continue;
      const auto [strict, lenient] = table == 1   ? std::pair{d.objects, d.objects_lenient}
                                     : table == 2 ? std::pair{d.atoms, d.atoms_lenient}
                                                  : std::pair{d.goal, d.goal_lenient};
      rows.push_back({ProdgPaperRow(d.domain),
                      {absl::StrFormat("%.3f", strict.f1), absl::StrFormat("%.3f", lenient.f1)},
                      {}});
    }
    absl::StrAppend(&out, "\n## ", titles[table - 1], " (paper Table ", table, ")\n\n",
                    paper.Markdown(table, {"this run: F1", "this run: F1 (lenient)"}, rows));
  }
  absl::StrAppend(&out,
                  "\nThe paper's Symbolizer columns average per-instance F1 with the lenient "
                  "matching; its ViLaIn GPT-4† columns pool ViLaIn's published outputs, which "
                  "`eval prodg --outputs DIR --protocol vilain` scores. Paper cells read `ours / "
                  "paper` (client/eval/data/paper_tables.tsv); `n/r (hosted VLM)`: needs a hosted "
                  "VLM, not reproducible here.\n");
  return out;
}

std::string SweepMarkdown(const std::vector<InstanceResult>& results, const RunInfo& info) {
  std::string out = "# Symbolizer noise sweep\n\n";
  absl::StrAppend(&out, Header(info));
  absl::StrAppend(&out,
                  "The `noisy` grounder drops each true atom with probability r and adds about "
                  "r x |true atoms| spurious well-typed atoms; r is the noise rate.\n\n"
                  "| suite | noise rate | instances | success rate | grounding F1 (atoms, micro) | "
                  "valid on grounded problem | mean expansions |\n|---|---|---|---|---|---|---|\n");
  std::map<std::pair<std::string, double>, std::vector<InstanceResult>> cells;
  std::vector<std::string> order;
  for (const InstanceResult& r : results) {
    if (std::find(order.begin(), order.end(), r.suite) == order.end()) order.push_back(r.suite);
    cells[{r.suite, r.noise_rate}].push_back(r);
  }
  for (const std::string& suite : order) {
    for (const auto& [key, rows] : cells) {
      if (key.first != suite) continue;
      const Summary s = Summarize(rows, SuiteKey).front();
      absl::StrAppendFormat(&out, "| %s | %.3f | %d | %s | %.3f | %s | %.1f |\n", suite, key.second,
                            s.instances, Pct(s.successes, s.instances), s.atoms_f1,
                            Pct(s.valid_on_generated, s.instances), s.mean_expanded);
    }
  }
  return out;
}

absl::Status WriteResultsAndMarkdown(const std::string& out_dir, const RunInfo& info,
                                     nlohmann::json rows, const std::string& markdown) {
  const nlohmann::json doc = {{"command", info.command},
                              {"configuration", info.configuration},
                              {"versions", Versions()},
                              {"wall_seconds", info.wall_seconds},
                              {"results", std::move(rows)}};
  SYM_RETURN_IF_ERROR(MakeOutputFolder(out_dir));
  SYM_RETURN_IF_ERROR(WriteFile(out_dir + "/results.json", doc.dump(2) + "\n"));
  return WriteFile(out_dir + "/report.md", markdown);
}

absl::Status WriteReport(const std::string& out_dir, const std::vector<InstanceResult>& results,
                         const RunInfo& info, bool sweep) {
  nlohmann::json rows = nlohmann::json::array();
  for (const InstanceResult& r : results) rows.push_back(ResultJson(r));
  SYM_RETURN_IF_ERROR(WriteResultsAndMarkdown(
      out_dir, info, std::move(rows),
      sweep ? SweepMarkdown(results, info) : PlanningMarkdown(results, info)));

  // Search time vs problem size, one series per suite (noise-free runs only in a sweep).
  Chart time_chart;
  time_chart.title = "Search time vs problem size";
  time_chart.x_label = "objects in the task";
  time_chart.y_label = "search seconds";
  time_chart.lines = false;
  time_chart.log_y = true;
  std::vector<std::string> order;
  for (const InstanceResult& r : results) {
    if (std::find(order.begin(), order.end(), r.suite) == order.end()) order.push_back(r.suite);
  }
  const double first_rate = results.empty() ? 0 : results.front().noise_rate;
  for (const std::string& suite : order) {
    Series s{suite, {}};
    for (const InstanceResult& r : results) {
      if (r.suite == suite && r.noise_rate == first_rate && r.success) {
        s.points.emplace_back(r.size, std::max(r.stats.search_seconds, 1e-6));
      }
    }
    if (!s.points.empty()) time_chart.series.push_back(std::move(s));
  }
  if (absl::StatusOr<std::string> png = DrawChartPng(time_chart); png.ok()) {
    SYM_RETURN_IF_ERROR(WriteFile(out_dir + "/search_time_vs_size.png", *png));
  }

  if (sweep) {
    Chart success;
    success.title = "Success rate vs grounding noise";
    success.x_label = "noise rate r (drop = spurious = r)";
    success.y_label = "success rate";
    Chart f1 = success;
    f1.title = "Success rate vs grounding F1 (atoms)";
    f1.x_label = "grounding F1 of the initial state (micro)";
    f1.lines = false;
    for (const std::string& suite : order) {
      std::map<double, std::vector<InstanceResult>> by_rate;
      for (const InstanceResult& r : results) {
        if (r.suite == suite) by_rate[r.noise_rate].push_back(r);
      }
      Series by_noise{suite, {}}, by_f1{suite, {}};
      for (const auto& [rate, rows] : by_rate) {
        const Summary s = Summarize(rows, SuiteKey).front();
        by_noise.points.emplace_back(rate, s.success_rate());
        by_f1.points.emplace_back(s.atoms_f1, s.success_rate());
      }
      success.series.push_back(std::move(by_noise));
      f1.series.push_back(std::move(by_f1));
    }
    SYM_ASSIGN_OR_RETURN(std::string png, DrawChartPng(success));
    SYM_RETURN_IF_ERROR(WriteFile(out_dir + "/noise_sweep.png", png));
    SYM_ASSIGN_OR_RETURN(std::string png_f1, DrawChartPng(f1));
    SYM_RETURN_IF_ERROR(WriteFile(out_dir + "/success_vs_f1.png", png_f1));
  }
  return absl::OkStatus();
}

}  // namespace symbolizer::eval
