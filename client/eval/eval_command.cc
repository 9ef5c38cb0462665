#include "client/eval/eval_command.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "client/cli/flags.h"
#include "client/eval/execution_eval.h"
#include "client/eval/grounding_eval.h"
#include "client/eval/prodg_score.h"
#include "client/eval/report.h"
#include "client/eval/runner.h"
#include "client/eval/suites.h"
#include "core/grounding/grounder_config.h"
#include "core/grounding/grounder_factory.h"
#include "core/grounding/vlm/provider.h"
#include "core/util/file_io.h"
#include "core/util/status_macros.h"
#include "server/grounding/grounder_flags.h"
#include "sim/simulator.h"

#if SYMBOLIZER_HAVE_VLM
#include "client/eval/baselines.h"
#include "core/grounding/vlm/vlm_client.h"
#endif

#ifndef SYMBOLIZER_DEFAULT_DATA_DIR
#define SYMBOLIZER_DEFAULT_DATA_DIR "/work/shared/data"
#endif

// The harness's own flags carry an eval_ prefix so they cannot clash with other commands'; the
// user-facing spellings (--suite, --pairs, --seed, --out, --noise-rates, ...) are aliases.
ABSL_FLAG(std::string, eval_pairs, "", "eval prodg: file of generated<TAB>truth problem paths");
ABSL_FLAG(
    std::string, eval_outputs, "",
    "eval prodg: a folder in ViLaIn's results layout (<domain>/<step>/problems/problemK.pddl), "
    "scored against the ProDG problems under --data");
ABSL_FLAG(std::string, eval_protocol, "strict",
          "eval prodg: strict (the file read as a whole) or vilain (ViLaIn's section rules)");
ABSL_FLAG(std::string, eval_suite, "dev", "eval planning: suite name(s), comma separated, or dev");
ABSL_FLAG(std::vector<std::string>, eval_noise_rates, {},
          "eval planning: noise sweep rates (noisy grounder, drop = spurious = rate)");
ABSL_FLAG(uint64_t, eval_seed, 0, "eval planning: seed of the noisy grounder");
ABSL_FLAG(std::string, eval_out, "",
          "eval planning: report folder (report.md, results.json, PNGs)");
ABSL_FLAG(int, eval_instances, 0, "eval planning: at most this many instances per suite; 0: all");
ABSL_FLAG(std::string, eval_data, SYMBOLIZER_DEFAULT_DATA_DIR, "eval: the shared data folder");
ABSL_FLAG(double, eval_instance_deadline, 300,
          "eval planning: seconds for one instance's whole pipeline; 0: none");
ABSL_FLAG(std::string, eval_baseline, "",
          "eval planning: methods to run, comma separated: symbolizer (default), vlm-plan, "
          "vlm-heuristic (the VLM from the --provider/--base-url/--model flags)");
ABSL_FLAG(std::vector<std::string>, eval_disturbances, {},
          "eval execution: disturbance rates per step (slip = knock = rate); default 0");
ABSL_FLAG(int, eval_max_looks, 7,
          "eval execution: most looks at one state before the closed loop believes it (1: one)");
ABSL_FLAG(int, eval_look_margin, 3, "eval execution: looks by which every atom must be settled");
ABSL_FLAG(std::vector<std::string>, eval_domains, {},
          "eval grounding: domain folder names to evaluate (default: all under --data)");

namespace symbolizer::cli {
namespace {

std::string Usage() {
  const std::string grounders = Alternatives(GrounderBackends().Names());
  return absl::StrCat(
      "usage: symbolizer eval prodg (--domain FILE --pairs FILE | --outputs DIR [--data DIR])\n"
      "                  [--protocol strict|vilain] [--format text|json] [--engine E]\n"
      "       symbolizer eval planning [--suite NAME[,NAME...]|dev] [--engine E]\n"
      "                  [--grounding ",
      grounders,
      "] [--noise-rates 0,0.05,0.1] [--seed S]\n"
      "                  [--baseline symbolizer,vlm-plan,vlm-heuristic]\n"
      "                  [--out DIR] [--instances N] [--data DIR] [--format text|json]\n"
      "                  [--max_expansions N] [--time_limit S] [--engine_options k=v,...]\n"
      "       symbolizer eval execution [--suite NAME[,NAME...]|dev] [--disturbances 0,0.1]\n"
      "                  [--noise-rates 0,0.05] [--seed S] [--out DIR] [--instances N] [--data "
      "DIR]\n"
      "                  [--engine E] [--max_expansions N] [--time_limit S] [--format text|json]\n"
      "       symbolizer eval grounding [--data DIR] [--domains a,b] [--grounding ",
      grounders,
      "]\n"
      "                  [--noise_drop R --noise_spurious R --seed S] [--instances N]\n"
      "                  [--out DIR] [--format text|json]\n"
      "VLM (--grounding vlm, --baseline vlm-*): --provider ",
      Alternatives(vlm::ProviderRegistry().Names()),
      "\n"
      "       --base-url URL --model NAME [--examples DIR] [--num-examples K] [--temperature T]\n"
      "       [--vlm-seed S] [--timeout S] [--max-tokens N] [--max-retries N] [--api-key-env VAR]\n"
      "       [--api-key-file FILE] [--cache-dir DIR --cache-mode off|record|replay]\n"
      "suites (--suite; dev: all of them, in this order):\n",
      eval::SuiteListing());
}

// User spelling -> registered flag name.
std::string FlagAlias(std::string name) {
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  static constexpr std::pair<const char*, const char*> kAliases[] = {
      {"pairs", "eval_pairs"},
      {"outputs", "eval_outputs"},
      {"protocol", "eval_protocol"},
      {"suite", "eval_suite"},
      {"noise_rates", "eval_noise_rates"},
      {"seed", "eval_seed"},
      {"out", "eval_out"},
      {"instances", "eval_instances"},
      {"data", "eval_data"},
      {"grounding", "backend"},
      {"instance_deadline", "eval_instance_deadline"},
      {"baseline", "eval_baseline"},
      {"domains", "eval_domains"},
      {"disturbances", "eval_disturbances"},
      {"max_looks", "eval_max_looks"},
      {"look_margin", "eval_look_margin"},
  };
  for (const auto& [from, to] : kAliases) {
    if (name == from) return to;
  }
  // The VLM settings, spelled as `symbolizer ground` spells them.
  if (absl::string_view vlm = VlmFlagForShortName(name); !vlm.empty()) {
    return std::string(vlm);
  }
  return name;
}

// Rewrites "--name[=value]" flag names through FlagAlias; other arguments stay.
std::vector<std::string> RewriteFlags(int argc, char** argv, std::vector<std::string>* given) {
  std::vector<std::string> out;
  for (int i = 0; i < argc; ++i) {
    std::string arg = argv[i];
    if (i > 0 && arg.size() > 2 && arg[0] == '-' && arg != "--") {
      const size_t dashes = arg[1] == '-' ? 2 : 1;
      const size_t eq = arg.find('=');
      std::string name =
          arg.substr(dashes, eq == std::string::npos ? std::string::npos : eq - dashes);
      std::string rest = eq == std::string::npos ? "" : arg.substr(eq);
      name = FlagAlias(name);
      given->push_back(name);
      arg = absl::StrCat("--", name, rest);
    }
    out.push_back(std::move(arg));
  }
  return out;
}

bool Given(const std::vector<std::string>& given, const std::string& name) {
  return std::find(given.begin(), given.end(), name) != given.end();
}

// The shared budget flags, with the harness's defaults where they are unset (an evaluation
// must terminate).
Budget EvalBudget(int64_t default_expansions, double default_seconds) {
  Budget budget = BudgetFromFlags();
  if (budget.max_expansions <= 0) budget.max_expansions = default_expansions;
  if (budget.max_time == absl::InfiniteDuration()) budget.max_time = absl::Seconds(default_seconds);
  return budget;
}

nlohmann::json BudgetJson(const Budget& b) {
  return {{"max_expansions", b.max_expansions},
          {"max_generated", b.max_generated},
          {"max_successor_calls", b.max_successor_calls},
          {"max_seconds", absl::ToDoubleSeconds(b.max_time)}};
}

int Fail(const std::string& sub, const absl::Status& status) {
  std::cerr << "symbolizer eval " << sub << ": " << status.message() << " ["
            << absl::StatusCodeToString(status.code()) << "]\n";
  return 2;
}

// The ProDG folder under --data: its prodg/ when there is one (the shared data folder).
std::string ProdgTruthDir() {
  const std::filesystem::path data = absl::GetFlag(FLAGS_eval_data);
  std::error_code ec;
  return std::filesystem::is_directory(data / "prodg", ec) ? (data / "prodg").string()
                                                           : data.string();
}

// --outputs DIR: every domain and step of ViLaIn's layout, under both protocols side by side.
int RunProdgOutputs(const eval::ProdgOptions& options, SimulatorPort& simulator) {
  absl::StatusOr<std::vector<eval::ProdgGroup>> groups =
      eval::ListVilainOutputs(absl::GetFlag(FLAGS_eval_outputs), ProdgTruthDir());
  if (!groups.ok()) return Fail("prodg", groups.status());
  std::vector<eval::ProdgGroupScore> scores;
  for (eval::ProdgGroup& group : *groups) {
    absl::StatusOr<std::string> domain = ReadFile(group.domain_path);
    if (!domain.ok()) return Fail("prodg", domain.status());
    absl::StatusOr<eval::ProdgScore> score =
        eval::ScoreProdg(*domain, group.pairs, options, simulator);
    eval::ProdgOptions other = options;
    other.plan = false;
    other.protocol = options.protocol == eval::ProdgProtocol::kStrict
                         ? eval::ProdgProtocol::kVilain
                         : eval::ProdgProtocol::kStrict;
    absl::StatusOr<eval::ProdgScore> other_score =
        score.ok() ? eval::ScoreProdg(*domain, group.pairs, other, simulator) : score;
    if (!other_score.ok()) {
      return Fail("prodg", absl::Status(other_score.status().code(),
                                        WithFilePaths(std::string(other_score.status().message()),
                                                      group.domain_path, "")));
    }
    scores.push_back({std::move(group), std::move(*score), std::move(*other_score)});
  }
  if (absl::GetFlag(FLAGS_format) == "json") {
    std::cout << eval::ProdgGroupsJson(scores).dump(2) << "\n";
  } else {
    std::cout << eval::ProdgGroupsMarkdown(scores);
  }
  return 0;
}

int RunProdg(const std::vector<std::string>& given) {
  eval::ProdgOptions options;
  absl::StatusOr<eval::ProdgProtocol> protocol =
      eval::ParseProdgProtocol(absl::GetFlag(FLAGS_eval_protocol));
  if (!protocol.ok()) return Fail("prodg", protocol.status());
  options.protocol = *protocol;
  if (Given(given, "engine")) options.engine = absl::GetFlag(FLAGS_engine);
  absl::StatusOr<EngineOptions> engine_options = EngineOptionsFromFlags();
  if (!engine_options.ok()) return Fail("prodg", engine_options.status());
  options.engine_options = *engine_options;
  options.budget = EvalBudget(1000000, 60);
  sim::WorldRegistry registry;
  sim::RegisterBuiltinWorlds(registry);
  sim::Simulator simulator(registry);
  if (!absl::GetFlag(FLAGS_eval_outputs).empty()) return RunProdgOutputs(options, simulator);

  const std::string domain_path = absl::GetFlag(FLAGS_domain);
  const std::string pairs_path = absl::GetFlag(FLAGS_eval_pairs);
  if (domain_path.empty() || pairs_path.empty()) {
    std::cerr << "symbolizer eval prodg: --domain FILE and --pairs FILE (or --outputs DIR) are "
                 "required\n"
              << Usage();
    return 2;
  }
  absl::StatusOr<std::string> domain = ReadFile(domain_path);
  if (!domain.ok()) return Fail("prodg", domain.status());
  absl::StatusOr<std::string> pairs_text = ReadFile(pairs_path);
  if (!pairs_text.ok()) return Fail("prodg", pairs_text.status());
  absl::StatusOr<std::vector<eval::ProdgPair>> pairs =
      eval::ParsePairs(*pairs_text, std::filesystem::path(pairs_path).parent_path().string());
  if (!pairs.ok()) return Fail("prodg", pairs.status());
  absl::StatusOr<eval::ProdgScore> score = eval::ScoreProdg(*domain, *pairs, options, simulator);
  if (!score.ok()) {
    return Fail("prodg", absl::Status(score.status().code(),
                                      WithFilePaths(std::string(score.status().message()),
                                                    domain_path, "")));
  }
  if (absl::GetFlag(FLAGS_format) == "json") {
    std::cout << eval::ProdgScoreJson(*score).dump(2) << "\n";
  } else {
    std::cout << eval::ProdgScoreText(*score);
  }
  return 0;
}

// A list of rates in [0, 1] from a flag's values.
absl::StatusOr<std::vector<double>> Rates(const std::vector<std::string>& texts,
                                          const std::string& flag) {
  std::vector<double> rates;
  for (const std::string& text : texts) {
    if (text.empty()) continue;
    double rate = 0;
    if (!absl::SimpleAtod(text, &rate) || !(rate >= 0 && rate <= 1)) {
      return absl::InvalidArgumentError(
          absl::StrCat("--", flag, ": '", text, "' is not a rate in [0, 1]"));
    }
    rates.push_back(rate);
  }
  return rates;
}

absl::StatusOr<std::vector<double>> NoiseRates() {
  return Rates(absl::GetFlag(FLAGS_eval_noise_rates), "noise-rates");
}

// --suite: the suites' names ("dev": all) and their instances. A suite whose world this build
// lacks is named on stderr and left out.
absl::StatusOr<std::vector<eval::Instance>> SuiteInstances(const std::string& sub,
                                                           const sim::WorldRegistry& registry,
                                                           std::vector<std::string>* names) {
  for (absl::string_view name : absl::StrSplit(absl::GetFlag(FLAGS_eval_suite), ',')) {
    if (name == "dev") {
      for (const std::string& s : eval::SuiteNames()) names->push_back(s);
    } else if (!name.empty()) {
      names->emplace_back(name);
    }
  }
  eval::SuiteOptions suite_options;
  suite_options.data_dir = absl::GetFlag(FLAGS_eval_data);
  suite_options.max_instances = absl::GetFlag(FLAGS_eval_instances);
  std::vector<eval::Instance> instances;
  for (const std::string& name : *names) {
    SYM_ASSIGN_OR_RETURN(std::vector<eval::Instance> suite,
                         eval::BuildSuite(name, suite_options, registry));
    if (suite.empty()) {
      std::cerr << "symbolizer eval " << sub << ": suite " << name
                << " has no instances in this build (its world is not registered)\n";
    }
    for (eval::Instance& i : suite) instances.push_back(std::move(i));
  }
  return instances;
}

// --baseline: the methods to run; default Symbolizer alone.
absl::StatusOr<std::vector<std::string>> Methods() {
  const std::vector<std::string> known = {"symbolizer", "vlm-plan", "vlm-heuristic"};
  std::vector<std::string> methods;
  for (absl::string_view name : absl::StrSplit(absl::GetFlag(FLAGS_eval_baseline), ',')) {
    if (name.empty()) continue;
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      return absl::InvalidArgumentError(absl::StrCat("--baseline: unknown method '", name,
                                                     "'; known: ", absl::StrJoin(known, ", ")));
    }
    if (std::find(methods.begin(), methods.end(), name) == methods.end())
      methods.emplace_back(name);
  }
  if (methods.empty()) methods.push_back("symbolizer");
  return methods;
}

int RunGrounding(const std::vector<std::string>& given, const std::string& command_line) {
  const auto started = std::chrono::steady_clock::now();
  GrounderConfig grounder = server::GrounderConfigFromFlags();
  if (Given(given, "eval_seed")) grounder.noise.seed = absl::GetFlag(FLAGS_eval_seed);
  std::vector<std::string> only;
  for (const std::string& d : absl::GetFlag(FLAGS_eval_domains)) {
    if (!d.empty()) only.push_back(d);
  }
  const std::string data_dir = absl::GetFlag(FLAGS_eval_data);
  absl::StatusOr<std::vector<eval::GroundingDomain>> data =
      eval::LoadGroundingData(data_dir, only, absl::GetFlag(FLAGS_eval_instances));
  if (!data.ok()) return Fail("grounding", data.status());
  eval::GroundingEvalConfig config;
  config.grounder = grounder;
  config.instance_deadline_seconds = absl::GetFlag(FLAGS_eval_instance_deadline);
  absl::StatusOr<eval::GroundingEvalResult> result = eval::RunGroundingEval(*data, config);
  if (!result.ok()) return Fail("grounding", result.status());
  eval::RunInfo info;
  info.command = command_line;
  info.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::vector<std::string> domains;
  for (const eval::GroundingDomain& d : *data) domains.push_back(d.name);
  info.configuration = {{"grounding", grounder.backend},
                        {"data", data_dir},
                        {"domains", domains},
                        {"max_instances_per_domain", absl::GetFlag(FLAGS_eval_instances)}};
  if (grounder.backend == "noisy") {
    info.configuration["noise"] = {{"drop", grounder.noise.drop_atom_rate},
                                   {"spurious", grounder.noise.spurious_atom_rate},
                                   {"seed", grounder.noise.seed}};
  }
  if (grounder.backend == "vlm") {
    info.configuration["vlm"] = {
        {"provider", grounder.vlm.provider},
        {"model", grounder.vlm.model},
        {"base_url", grounder.vlm.base_url},
        {"examples", grounder.vlm.examples_dir.empty() ? "the query's domain folder"
                                                       : grounder.vlm.examples_dir},
        {"num_examples", grounder.vlm.num_examples},
        {"temperature", grounder.vlm.temperature}};
  }
  const std::string out_dir = absl::GetFlag(FLAGS_eval_out);
  if (!out_dir.empty()) {
    absl::Status written = eval::WriteGroundingReport(out_dir, *result, info);
    if (!written.ok()) return Fail("grounding", written);
  }
  if (absl::GetFlag(FLAGS_format) == "json") {
    std::cout << eval::GroundingEvalJson(*result, info).dump(2) << "\n";
  } else {
    std::cout << eval::GroundingEvalMarkdown(*result, info);
  }
  if (result->errors > 0 && result->errors == static_cast<int>(result->instances.size())) return 2;
  return result->errors > 0 ? 1 : 0;
}

// --format json: the run and its rows on stdout.
void PrintJson(const eval::RunInfo& info, const nlohmann::json& rows) {
  std::cout << nlohmann::json{{"command", info.command},
                              {"configuration", info.configuration},
                              {"wall_seconds", info.wall_seconds},
                              {"results", rows}}
                   .dump(2)
            << "\n";
}

// The engine (the paper's unless --engine names another), its options, the budget per plan and
// the deadline per instance.
absl::StatusOr<eval::RunConfig> RunConfigFromFlags(const std::vector<std::string>& given) {
  eval::RunConfig config;
  if (Given(given, "engine")) config.engine = absl::GetFlag(FLAGS_engine);
  SYM_ASSIGN_OR_RETURN(config.engine_options, EngineOptionsFromFlags());
  config.budget = EvalBudget(500000, 120);
  config.instance_deadline_seconds = absl::GetFlag(FLAGS_eval_instance_deadline);
  return config;
}

int RunPlanning(const std::vector<std::string>& given, const std::string& command_line) {
  const auto started = std::chrono::steady_clock::now();
  absl::StatusOr<std::vector<double>> rates = NoiseRates();
  if (!rates.ok()) return Fail("planning", rates.status());
  const bool sweep = !rates->empty();
  GrounderConfig base = server::GrounderConfigFromFlags();
  if (sweep && base.backend == "oracle") base.backend = "noisy";
  if (sweep && base.backend != "noisy") {
    return Fail("planning",
                absl::InvalidArgumentError(
                    "--noise-rates sweeps the noisy grounder; --grounding must be noisy"));
  }
  if (Given(given, "eval_seed")) base.noise.seed = absl::GetFlag(FLAGS_eval_seed);
  absl::StatusOr<std::vector<std::string>> methods = Methods();
  if (!methods.ok()) return Fail("planning", methods.status());
  const bool uses_vlm_baseline = std::any_of(
      methods->begin(), methods->end(), [](const std::string& m) { return m != "symbolizer"; });
  if (sweep && uses_vlm_baseline) {
    return Fail("planning", absl::InvalidArgumentError(
                                "--noise-rates and the VLM baselines cannot be combined"));
  }
#if SYMBOLIZER_HAVE_VLM
  std::unique_ptr<vlm::VlmClient> vlm_client;
  if (uses_vlm_baseline) {
    absl::StatusOr<std::unique_ptr<vlm::VlmClient>> made = vlm::MakeVlmClient(base.vlm);
    if (!made.ok()) return Fail("planning", made.status());
    vlm_client = std::move(made).value();
  }
#else
  if (uses_vlm_baseline) {
    return Fail("planning",
                absl::UnimplementedError(
                    "this build has no VLM backend (core/grounding/vlm) for the baselines"));
  }
#endif

  sim::WorldRegistry registry;
  sim::RegisterBuiltinWorlds(registry);
  sim::Simulator simulator(registry);
  std::vector<std::string> suite_names;
  absl::StatusOr<std::vector<eval::Instance>> loaded =
      SuiteInstances("planning", registry, &suite_names);
  if (!loaded.ok()) return Fail("planning", loaded.status());
  const std::vector<eval::Instance>& instances = *loaded;

  absl::StatusOr<eval::RunConfig> run_config = RunConfigFromFlags(given);
  if (!run_config.ok()) return Fail("planning", run_config.status());
  eval::RunConfig config = *run_config;

  std::vector<double> run_rates = sweep ? *rates : std::vector<double>{base.noise.drop_atom_rate};
  std::vector<eval::InstanceResult> results;
  for (double rate : run_rates) {
    GrounderConfig grounder_config = base;
    if (sweep) {
      grounder_config.noise.drop_atom_rate = rate;
      grounder_config.noise.spurious_atom_rate = rate;
    }
    absl::StatusOr<std::unique_ptr<Grounder>> grounder = MakeGrounder(grounder_config);
    if (!grounder.ok()) return Fail("planning", grounder.status());
    config.grounder = grounder_config;
    config.noise_rate = grounder_config.backend == "noisy" ? rate : 0;
    for (const std::string& method : *methods) {
      for (const eval::Instance& instance : instances) {
        eval::InstanceResult r;
#if SYMBOLIZER_HAVE_VLM
        if (method == eval::kMethodVlmPlan) {
          r = eval::RunVlmPlanInstance(instance, *vlm_client, simulator, config);
        } else if (method == eval::kMethodVlmHeuristic) {
          r = eval::RunVlmHeuristicInstance(instance, **grounder, *vlm_client, simulator, config);
        } else
#endif
        {
          r = eval::RunInstance(instance, **grounder, simulator, config);
        }
        r.noise_rate = config.noise_rate;
        std::cerr << absl::StrFormat(
            "%-18s %-13s %-36s noise %.3f  %s  len %3d  exp %7d  vlm %4d  %.3fs%s\n", r.suite,
            r.method, r.name, r.noise_rate, r.success ? "SUCCESS" : "FAILED ", r.plan_length,
            r.stats.expanded, r.usage.vlm_calls, r.total_seconds,
            r.success ? "" : absl::StrCat("  (", r.error.empty() ? r.failure : r.error, ")"));
        results.push_back(std::move(r));
      }
    }
  }

  eval::RunInfo info;
  info.command = command_line;
  info.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  info.configuration = {{"suites", suite_names},
                        {"engine", config.engine},
                        {"engine_options", config.engine_options},
                        {"budget_per_instance", BudgetJson(config.budget)},
                        {"instance_deadline_seconds", config.instance_deadline_seconds},
                        {"grounding", base.backend},
                        {"noise_seed", base.noise.seed},
                        {"noise_rates", run_rates},
                        {"data", absl::GetFlag(FLAGS_eval_data)},
                        {"max_instances_per_suite", absl::GetFlag(FLAGS_eval_instances)},
                        {"prodg_engine", "astar"},
                        {"methods", *methods}};
  if (base.backend == "vlm" || uses_vlm_baseline) {
    info.configuration["vlm"] = {{"provider", base.vlm.provider},
                                 {"model", base.vlm.model},
                                 {"base_url", base.vlm.base_url},
                                 {"num_examples", base.vlm.num_examples},
                                 {"temperature", base.vlm.temperature}};
  }
  const std::string out_dir = absl::GetFlag(FLAGS_eval_out);
  if (!out_dir.empty()) {
    absl::Status written = eval::WriteReport(out_dir, results, info, sweep);
    if (!written.ok()) return Fail("planning", written);
  }
  if (absl::GetFlag(FLAGS_format) == "json") {
    nlohmann::json rows = nlohmann::json::array();
    for (const eval::InstanceResult& r : results) rows.push_back(eval::ResultJson(r));
    PrintJson(info, rows);
  } else {
    std::cout << (sweep ? eval::SweepMarkdown(results, info)
                        : eval::PlanningMarkdown(results, info));
  }
  if (sweep) return 0;
  for (const eval::InstanceResult& r : results) {
    if (!r.success) return 1;
  }
  return 0;
}

int RunExecution(const std::vector<std::string>& given, const std::string& command_line) {
  const auto started = std::chrono::steady_clock::now();
  eval::ExecutionEvalConfig config;
  absl::StatusOr<std::vector<double>> disturbances =
      Rates(absl::GetFlag(FLAGS_eval_disturbances), "disturbances");
  if (!disturbances.ok()) return Fail("execution", disturbances.status());
  if (!disturbances->empty()) config.disturbances = *disturbances;
  absl::StatusOr<std::vector<double>> noise = NoiseRates();
  if (!noise.ok()) return Fail("execution", noise.status());
  if (!noise->empty()) config.noise_rates = *noise;
  config.seed = absl::GetFlag(FLAGS_eval_seed);
  config.max_looks = absl::GetFlag(FLAGS_eval_max_looks);
  config.look_margin = absl::GetFlag(FLAGS_eval_look_margin);
  if (config.max_looks < 1 || config.look_margin < 1) {
    return Fail("execution", absl::InvalidArgumentError("--max_looks and --look_margin: >= 1"));
  }
  absl::StatusOr<eval::RunConfig> run_config = RunConfigFromFlags(given);
  if (!run_config.ok()) return Fail("execution", run_config.status());
  config.run = *run_config;
  sim::WorldRegistry registry;
  sim::RegisterBuiltinWorlds(registry);
  std::vector<std::string> suite_names;
  absl::StatusOr<std::vector<eval::Instance>> instances =
      SuiteInstances("execution", registry, &suite_names);
  if (!instances.ok()) return Fail("execution", instances.status());
  absl::StatusOr<std::vector<eval::ExecutionRun>> runs = eval::RunExecutionEval(*instances, config);
  if (!runs.ok()) return Fail("execution", runs.status());

  eval::RunInfo info;
  info.command = command_line;
  info.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  info.configuration = {{"suites", suite_names},
                        {"engine", config.run.engine},
                        {"engine_options", config.run.engine_options},
                        {"budget_per_plan", BudgetJson(config.run.budget)},
                        {"instance_deadline_seconds", config.run.instance_deadline_seconds},
                        {"disturbances", config.disturbances},
                        {"noise_rates", config.noise_rates},
                        {"seed", config.seed},
                        {"max_looks", config.max_looks},
                        {"look_margin", config.look_margin},
                        {"data", absl::GetFlag(FLAGS_eval_data)},
                        {"max_instances_per_suite", absl::GetFlag(FLAGS_eval_instances)}};
  const std::string out_dir = absl::GetFlag(FLAGS_eval_out);
  if (!out_dir.empty()) {
    absl::Status written = eval::WriteExecutionReport(out_dir, *runs, info);
    if (!written.ok()) return Fail("execution", written);
  }
  if (absl::GetFlag(FLAGS_format) == "json") {
    nlohmann::json rows = nlohmann::json::array();
    for (const eval::ExecutionRun& r : *runs) rows.push_back(eval::ExecutionRunJson(r));
    PrintJson(info, rows);
  } else {
    std::cout << eval::ExecutionMarkdown(*runs, info);
  }
  return 0;
}

}  // namespace

int RunEvalCommand(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "help") {
    (argc < 2 ? std::cerr : std::cout) << Usage();
    return argc < 2 ? 2 : 0;
  }
  const std::string sub = argv[1];
  std::vector<std::string> given;
  std::vector<std::string> args = RewriteFlags(argc - 1, argv + 1, &given);
  std::vector<char*> raw;
  for (std::string& a : args) raw.push_back(a.data());
  if (int code = ParseCommandOrExit(static_cast<int>(raw.size()), raw.data(),
                                    absl::StrCat("eval ", sub), Usage());
      code >= 0) {
    return code;
  }
  std::string command_line = "symbolizer eval";
  for (int i = 1; i < argc; ++i) absl::StrAppend(&command_line, " ", argv[i]);
  if (sub == "prodg") return RunProdg(given);
  if (sub == "planning") return RunPlanning(given, command_line);
  if (sub == "grounding") return RunGrounding(given, command_line);
  if (sub == "execution") return RunExecution(given, command_line);
  std::cerr << "symbolizer eval: unknown subcommand '" << sub << "'\n" << Usage();
  return 2;
}

}  // namespace symbolizer::cli
