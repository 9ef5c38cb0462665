// bench_search: solved, plan length, expanded, expansions/s, time, memory and bytes per stored
// state for each engine x instance. Instances: the PDDLGym problems in the shared data, plus
// generated Blocksworld (PDDLGym's 4-operator blocks.pddl with action literals; 10, 15, 20, 30,
// 40 blocks, two seeds each) and Hanoi (hanoi.pddl; 6..12 disks, peg1 -> peg3), and ViPlan's
// symbolic problems. Every plan is
// validated by replaying it with WorldTask::Step.
//
// The successor generator is injected (SuccessorSource): in-process (straight to the compiled
// world) and, with --remote, also through a real simulator gRPC server hosted in this process
// on loopback (EmbeddedServices, client::RemoteSimulator's Expand RPCs). With --remote every
// engine x instance runs both ways, one after the other, and the remote row carries the ratios
// of its expansions per wall second and per process-CPU second to the in-process row's
// ("ratio w/c").
//
//   bench_search [--engines=gbfs,astar,...] [--instances=SUBSTR,...] [--time-limit=SECONDS]
//                [--cpu-time-limit=SECONDS] [--max-expansions=N] [--batch=N]
//                [--remote[=ADDRESS]] [--remote-batch=N] [--remote-in-flight=N] [--fd=PATH]
//                [--cli=PATH] [--coverage-table=FILE] [--json=FILE] [--list]
// --fd (or $FAST_DOWNWARD): Fast Downward's fast-downward.py, built outside the repository as a
// measuring instrument; gbfs and astar rows then come with its same search beside them and the
// ratio of rates, and fd-gbfs / fd-astar / fd-lama-first can be named as engines. Skipped when
// absent. --cli: the symbolizer CLI; every in-process row is followed by `symbolizer plan` on
// the same files with the same engine and limit (mode "cli": the path users take, its own
// process with the embedded services), whose figures come from its JSON answer; beside Fast
// Downward its ratio is its expansions per second of search over Fast Downward's.
// --coverage-table writes solved / instances per engine and instance group as markdown.
// --cpu-time-limit stops a search after that much CPU time (outcome CPU_LIMIT), for shared
// machines where other processes eat the wall-clock budget: the searching thread's CPU time
// in-process, the whole process's (search plus the server's threads) in remote mode.
// --batch is the in-process batch (states per Expand call, default 1); --remote-batch the states
// per Expand RPC (default 64, the planner's). Best-first engines expand the k best open nodes
// before seeing their children, so their expansion counts depend on the batch; pass the same
// value to both to compare like with like. --remote=ADDRESS uses a simulator service elsewhere
// (another process: its CPU is not in the process figures) instead of one in this process;
// --remote-in-flight caps the sub-batches of one call in flight (RemoteSimulatorOptions).
// An engine may carry options: "symbolizer:weight=5:g_ties=high"; "astar-blind" is astar with
// heuristic=blind.
// --instances keeps instances whose name contains any of the substrings ("gen-blocks-40",
// "hanoi-1", "pddlgym/blocks/"); the default is every instance. The JSON array goes to FILE,
// or to stdout after the table when --json is not given.
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "core/search/search.h"
#include "nlohmann/json.hpp"
#include "sim/generators/instance_generators.h"
#include "sim/pddl/pddl_world.h"
#include "sim/world/local_successor_generator.h"
#ifdef SYMBOLIZER_BENCH_REMOTE
#include "client/remote_simulator.h"
#include "server/embedded/embedded_services.h"
#endif

namespace symbolizer::bench {
namespace {

struct Instance {
  std::string name;
  std::string domain;
  std::string problem;
};

// Where successors come from: given the task's spec and its compiled form, a generator for one
// search (which polls `cancel`).
using SuccessorSource = std::function<absl::StatusOr<std::unique_ptr<SuccessorGenerator>>(
    const TaskSpec&, const std::shared_ptr<const sim::WorldTask>&, const CancellationFlag*)>;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<Instance> AllInstances() {
  const std::string data = std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/";
  std::vector<Instance> out;
  const std::vector<std::pair<std::string, std::string>> folders = {
      {"blocks", "blocks.pddl"},
      {"blocks_operator_actions", "blocks_operator_actions.pddl"},
      {"blocks_subgoal_problems_train", "blocks_operator_actions.pddl"},
      {"blocks_medium", "blocks_medium.pddl"},
      {"hanoi", "hanoi.pddl"},
      {"hanoi_operator_actions", "hanoi_operator_actions.pddl"}};
  for (const auto& [folder, domain_file] : folders) {
    std::error_code ec;
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(data + folder, ec)) {
      files.push_back(e.path().filename().string());
    }
    // problem2 before problem10.
    std::sort(files.begin(), files.end(), [](const std::string& a, const std::string& b) {
      return a.size() != b.size() ? a.size() < b.size() : a < b;
    });
    const std::string domain = ReadFile(data + domain_file);
    for (const std::string& f : files) {
      out.push_back(
          {absl::StrCat("pddlgym/", folder, "/", f), domain, ReadFile(data + folder + "/" + f)});
    }
  }
  const std::string blocks_domain = ReadFile(data + "blocks.pddl");
  for (int n : {10, 15, 20, 30, 40}) {
    for (uint64_t seed : {1, 2}) {
      out.push_back({absl::StrCat("gen-blocks-", n, "-s", seed), blocks_domain,
                     *sim::GenerateBlocksProblem(n, seed, sim::BlocksStyle::kPddlGym)});
    }
  }
  const std::string hanoi_domain = ReadFile(data + "hanoi.pddl");
  for (int n = 6; n <= 12; ++n) {
    out.push_back({absl::StrCat("gen-hanoi-", n), hanoi_domain, *sim::GenerateHanoiProblem(n)});
  }
  // ViPlan's symbolic problems (blocksworld and household), every .pddl under each domain's
  // folder but the domain itself.
  const std::string viplan = std::string(SYMBOLIZER_SHARED_DIR) + "/data/viplan/";
  for (const char* domain_dir : {"blocksworld", "household"}) {
    const std::string dir = viplan + domain_dir;
    const std::string domain = ReadFile(dir + "/domain.pddl");
    std::vector<std::string> files;
    std::error_code ec;
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir, ec)) {
      if (e.path().extension() == ".pddl" && e.path().filename() != "domain.pddl") {
        files.push_back(std::filesystem::relative(e.path(), dir).string());
      }
    }
    std::sort(files.begin(), files.end());
    for (const std::string& f : files) {
      out.push_back({absl::StrCat("viplan/", domain_dir, "/", f), domain, ReadFile(dir + "/" + f)});
    }
  }
  return out;
}

// Fast Downward (built outside the repository by ../shared/anchors/build-fast-downward.sh) as a
// measuring instrument: its fast-downward.py run on the same domain and problem files, its
// figures read from its log. "fd-gbfs" is eager_greedy([goalcount()]), "fd-astar"
// astar(goalcount()), "fd-lama-first" the lama-first alias.
struct FdRun {
  bool ran = false;
  bool solved = false;
  int64_t expanded = 0;
  int64_t plan_length = -1;
  int64_t registered_states = 0;
  double search_seconds = 0;
  double wall_seconds = 0;
  int64_t peak_memory_kb = 0;
};

// The search's own max_time, not only the driver's --search-time-limit: the driver's limit is
// a CPU rlimit that kills the search before it prints its statistics, while max_time ends it
// with "Time limit reached" and the figures of the states it expanded.
std::optional<std::string> FdSearchArgs(const std::string& engine, double time_limit) {
  const std::string max_time = absl::StrCat("max_time=", static_cast<int>(time_limit));
  if (engine == "fd-gbfs")
    return absl::StrCat("--search 'eager_greedy([goalcount()], ", max_time, ")'");
  if (engine == "fd-astar") return absl::StrCat("--search 'astar(goalcount(), ", max_time, ")'");
  if (engine == "fd-lama-first") return "";  // an alias, given before the files
  return std::nullopt;
}

// The number right after `label` in `log` (its last such occurrence), or -1: "Expanded " is
// also the start of "Expanded until last jump: ", which must not match.
double FdFigure(const std::string& log, const std::string& label) {
  for (size_t at = log.rfind(label); at != std::string::npos;
       at = at == 0 ? std::string::npos : log.rfind(label, at - 1)) {
    double value = -1;
    const std::string rest = log.substr(at + label.size(), 32);
    if (std::sscanf(rest.c_str(), "%lf", &value) == 1) return value;
  }
  return -1;
}

// An outside program run on the instance's files: `command(dir)` is the shell command, given
// the scratch folder that holds domain.pddl and problem.pddl; returns its standard output and
// the wall seconds it took.
struct OutsideRun {
  std::string output;
  double wall_seconds = 0;
};
OutsideRun RunOnInstanceFiles(const Instance& inst, const std::string& tag,
                              const std::function<std::string(const std::string&)>& command) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / absl::StrCat("bench_search_", tag, "_", ::getpid());
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "domain.pddl") << inst.domain;
  std::ofstream(dir / "problem.pddl") << inst.problem;
  OutsideRun run;
  const auto start = std::chrono::steady_clock::now();
  if (FILE* pipe = ::popen(command(dir.string()).c_str(), "r")) {
    char buffer[4096];
    while (size_t n = std::fread(buffer, 1, sizeof(buffer), pipe)) run.output.append(buffer, n);
    ::pclose(pipe);
  }
  run.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::filesystem::remove_all(dir);
  return run;
}

FdRun RunFastDownward(const std::string& fd, const Instance& inst, const std::string& engine,
                      double time_limit) {
  FdRun run;
  const std::optional<std::string> search = FdSearchArgs(engine, time_limit);
  if (!search.has_value()) return run;
  const std::string alias = engine == "fd-lama-first" ? "--alias lama-first " : "";
  const OutsideRun outside = RunOnInstanceFiles(inst, "fd", [&](const std::string& dir) {
    return absl::StrCat("cd '", dir, "' && python3 '", fd, "' ", alias, "--search-time-limit ",
                        static_cast<int>(time_limit) + 30, " domain.pddl problem.pddl ", *search,
                        " 2>&1");
  });
  const std::string& log = outside.output;
  run.wall_seconds = outside.wall_seconds;
  run.ran = log.find("search") != std::string::npos;
  run.solved = log.find("Solution found") != std::string::npos;
  run.expanded = static_cast<int64_t>(FdFigure(log, "Expanded "));
  run.plan_length = run.solved ? static_cast<int64_t>(FdFigure(log, "Plan length: ")) : -1;
  run.registered_states = static_cast<int64_t>(FdFigure(log, "Number of registered states: "));
  run.search_seconds = FdFigure(log, "Search time: ");
  run.peak_memory_kb = static_cast<int64_t>(FdFigure(log, "Peak memory: "));
  return run;
}

// Fast Downward's path: --fd, else $FAST_DOWNWARD; a directory means its fast-downward.py.
std::string FdPath(const std::string& flag) {
  std::string path = flag;
  if (path.empty()) {
    if (const char* env = std::getenv("FAST_DOWNWARD")) path = env;
  }
  if (!path.empty() && std::filesystem::is_directory(path)) path += "/fast-downward.py";
  return path.empty() || std::filesystem::exists(path) ? path : std::string();
}

// This thread's CPU time: on a shared, loaded machine wall time overstates the search's cost,
// so expansions/s are reported per CPU second as well.
double CpuSeconds(clockid_t clock = CLOCK_THREAD_CPUTIME_ID) {
  timespec ts;
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}
// The whole process: in remote mode the server's threads do the successor work.
double ProcessCpuSeconds() { return CpuSeconds(CLOCK_PROCESS_CPUTIME_ID); }

struct Flags {
  std::vector<std::string> engines;
  std::vector<std::string> instances;
  double time_limit = 60;
  double cpu_time_limit = 0;   // > 0: also stop after this many CPU seconds of the search thread
  int64_t max_expansions = 0;  // > 0: a fixed amount of work, so two builds' runs compare exactly
  size_t batch = 1;
  bool remote = false;
  std::string remote_address;  // --remote=ADDRESS: a simulator elsewhere, not in this process
  size_t remote_batch = 64;
  size_t remote_in_flight = 0;  // 0: RemoteSimulatorOptions' default
  std::string json_path;
  std::string fd;             // Fast Downward's fast-downward.py (--fd or $FAST_DOWNWARD)
  std::string cli;            // the symbolizer CLI (--cli): its `plan` as a row of its own
  std::string coverage_path;  // --coverage-table=FILE: a markdown coverage table
  bool list = false;
};

bool ParseFlags(int argc, char** argv, Flags& f) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* name) -> const char* {
      const std::string prefix = absl::StrCat("--", name, "=");
      return arg.rfind(prefix, 0) == 0 ? argv[i] + prefix.size() : nullptr;
    };
    if (const char* v = value("engines")) {
      f.engines = absl::StrSplit(v, ',', absl::SkipEmpty());
    } else if (const char* v = value("instances")) {
      f.instances = absl::StrSplit(v, ',', absl::SkipEmpty());
    } else if (const char* v = value("time-limit")) {
      if (!absl::SimpleAtod(v, &f.time_limit) || f.time_limit <= 0) return false;
    } else if (const char* v = value("max-expansions")) {
      if (!absl::SimpleAtoi(v, &f.max_expansions) || f.max_expansions <= 0) return false;
    } else if (const char* v = value("cpu-time-limit")) {
      if (!absl::SimpleAtod(v, &f.cpu_time_limit) || f.cpu_time_limit <= 0) return false;
    } else if (const char* v = value("batch")) {
      if (!absl::SimpleAtoi(v, &f.batch) || f.batch == 0) return false;
    } else if (const char* v = value("remote-batch")) {
      if (!absl::SimpleAtoi(v, &f.remote_batch) || f.remote_batch == 0) return false;
    } else if (const char* v = value("remote-in-flight")) {
      if (!absl::SimpleAtoi(v, &f.remote_in_flight) || f.remote_in_flight == 0) return false;
    } else if (arg == "--remote") {
      f.remote = true;
    } else if (const char* v = value("remote")) {
      f.remote = true;
      f.remote_address = v;
    } else if (const char* v = value("json")) {
      f.json_path = v;
    } else if (const char* v = value("fd")) {
      f.fd = v;
    } else if (const char* v = value("cli")) {
      f.cli = v;
    } else if (const char* v = value("coverage-table")) {
      f.coverage_path = v;
    } else if (arg == "--list") {
      f.list = true;
    } else {
      return false;
    }
  }
  return true;
}

// One search: engine label (with options) x instance x successor source; a JSON row.
nlohmann::json RunOne(const Instance& inst, const TaskSpec& spec,
                      const std::shared_ptr<const sim::WorldTask>& task, const std::string& engine,
                      const std::string& mode, const SuccessorSource& source, const Flags& flags) {
  const bool remote = mode == "remote";
  // A CPU-time limit, for loaded machines where wall time says little: the progress callback
  // runs on the searching thread, reads the CPU clock and cancels past the limit.
  CancellationFlag cpu_stop;
  auto successors = source(spec, task, &cpu_stop);
  if (!successors.ok()) {
    std::fprintf(stderr, "%s %s (%s): %s\n", inst.name.c_str(), engine.c_str(), mode.c_str(),
                 std::string(successors.status().message()).c_str());
    return nullptr;
  }
  SearchControl control;
  control.budget.max_time = absl::Seconds(flags.time_limit);
  control.budget.max_expansions = flags.max_expansions;
  control.cancel = &cpu_stop;
  auto cpu_now = remote ? ProcessCpuSeconds : [] { return CpuSeconds(); };
  const double cpu_begin = cpu_now();
  if (flags.cpu_time_limit > 0) {
    control.progress_interval = absl::Milliseconds(100);
    const double limit = flags.cpu_time_limit;
    control.on_progress = [&cpu_stop, cpu_begin, limit, cpu_now](const SearchProgress&) {
      if (cpu_now() - cpu_begin >= limit) cpu_stop.Cancel();
    };
  }
  EngineOptions options;
  // "astar-blind" selects A* with heuristic=blind; "name:key=value:key=value" sets options.
  std::vector<std::string> parts = absl::StrSplit(engine, ':');
  std::string name = parts[0];
  for (size_t k = 1; k < parts.size(); ++k) {
    std::vector<std::string> kv = absl::StrSplit(parts[k], absl::MaxSplits('=', 1));
    options[kv[0]] = kv.size() > 1 ? kv[1] : "";
  }
  if (name == "astar-blind") {
    name = "astar";
    options["heuristic"] = "blind";
  }
  const double cpu_start = CpuSeconds();
  const double process_cpu_start = ProcessCpuSeconds();
  auto r = RunSearch(name, options, task->info(), **successors, control);
  const double cpu = CpuSeconds() - cpu_start;
  const double process_cpu = ProcessCpuSeconds() - process_cpu_start;
  if (!r.ok()) {
    std::fprintf(stderr, "%s %s (%s): %s\n", inst.name.c_str(), engine.c_str(), mode.c_str(),
                 std::string(r.status().message()).c_str());
    return nullptr;
  }
  const bool cpu_limit = r->outcome == SearchOutcome::kCancelled && cpu_stop.cancelled();
  // An anytime engine stopped by the CPU limit keeps its best plan, as it does at a time limit.
  const bool solved =
      r->outcome == SearchOutcome::kSolved || (cpu_limit && !r->improvements.empty());
  const std::string outcome = solved      ? "SOLVED"
                              : cpu_limit ? "CPU_LIMIT"
                                          : SearchOutcomeName(r->outcome);
  const bool valid = solved && sim::PlanReachesGoal(*task, r->plan);
  const SearchStats& st = r->stats;
  const double rate = st.search_seconds > 0 ? st.expanded / st.search_seconds : 0;
  const double cpu_rate = cpu > 0 ? st.expanded / cpu : 0;
  const double process_cpu_rate = process_cpu > 0 ? st.expanded / process_cpu : 0;
  const double bytes_per_state =
      st.stored_states > 0 ? static_cast<double>(st.peak_memory_bytes) / st.stored_states : 0;
  return {{"instance", inst.name},
          {"engine", engine},
          {"mode", mode},
          {"batch", (*successors)->preferred_batch()},
          {"outcome", outcome},
          {"solved", solved},
          {"valid", valid},
          {"plan_length", solved ? static_cast<int64_t>(r->plan.size()) : -1},
          {"plans_found", r->improvements.size()},
          {"first_plan_length", solved ? r->improvements.front().length : -1},
          {"proven_optimal", r->proven_optimal},
          {"expanded", st.expanded},
          {"generated", st.generated},
          {"duplicates", st.duplicates},
          {"pruned_by_novelty", st.pruned_by_novelty},
          {"successor_calls", st.successor_calls},
          {"stored_states", st.stored_states},
          {"expansions_per_second", rate},
          {"search_seconds", st.search_seconds},
          {"cpu_seconds", cpu},
          {"expansions_per_cpu_second", cpu_rate},
          {"process_cpu_seconds", process_cpu},
          {"expansions_per_process_cpu_second", process_cpu_rate},
          {"peak_memory_bytes", st.peak_memory_bytes},
          {"bytes_per_state", bytes_per_state},
          {"atoms", task->info().atoms.size()},
          {"words_per_state", task->info().words_per_state()}};
}

// A Fast Downward run as a row with the keys of ours (CPU figures: FD runs alone in its process,
// its search time is what it reports).
nlohmann::json FdRow(const Instance& inst, const std::string& engine, const Flags& flags) {
  const FdRun fd = RunFastDownward(flags.fd, inst, engine, flags.time_limit);
  if (!fd.ran) {
    std::fprintf(stderr, "%s %s: Fast Downward did not run\n", inst.name.c_str(), engine.c_str());
    return nullptr;
  }
  const double rate = fd.search_seconds > 0 ? fd.expanded / fd.search_seconds : 0;
  const int64_t peak = fd.peak_memory_kb * 1024;
  return {{"instance", inst.name},
          {"engine", engine},
          {"mode", "fd"},
          {"batch", 1},
          {"outcome", fd.solved ? "SOLVED" : "NOT_SOLVED"},
          {"solved", fd.solved},
          {"valid", fd.solved},  // FD validates nothing here; its plans are not replayed
          {"plan_length", fd.plan_length},
          {"plans_found", fd.solved ? 1 : 0},
          {"proven_optimal", false},
          {"expanded", fd.expanded},
          {"generated", 0},
          {"duplicates", 0},
          {"pruned_by_novelty", 0},
          {"successor_calls", 0},
          {"stored_states", fd.registered_states},
          {"expansions_per_second", rate},
          {"search_seconds", fd.search_seconds},
          {"cpu_seconds", fd.search_seconds},
          {"expansions_per_cpu_second", rate},
          {"process_cpu_seconds", fd.wall_seconds},
          {"expansions_per_process_cpu_second", rate},
          {"peak_memory_bytes", peak},
          {"bytes_per_state",
           fd.registered_states > 0 ? static_cast<double>(peak) / fd.registered_states : 0}};
}

// `symbolizer plan` on the instance's files, as a row with the keys of ours: expansions per
// second of its search (stats.search_seconds), the whole process's wall time as process time.
nlohmann::json CliRow(const Instance& inst, const std::string& engine, const Flags& flags) {
  const OutsideRun outside = RunOnInstanceFiles(inst, "cli", [&](const std::string& dir) {
    return absl::StrCat(
        "'", flags.cli, "' plan --quiet --format json --engine '", engine, "' --time_limit ",
        flags.time_limit,
        flags.max_expansions > 0 ? absl::StrCat(" --max_expansions ", flags.max_expansions) : "",
        " --domain '", dir, "/domain.pddl' --problem '", dir, "/problem.pddl' 2>/dev/null");
  });
  const std::string& out = outside.output;
  const double wall = outside.wall_seconds;
  const nlohmann::json answer = nlohmann::json::parse(out, nullptr, false);
  if (answer.is_discarded() || !answer.contains("stats")) {
    std::fprintf(stderr, "%s %s: symbolizer plan gave no JSON answer\n", inst.name.c_str(),
                 engine.c_str());
    return nullptr;
  }
  const nlohmann::json& st = answer["stats"];
  const bool solved = answer.value("outcome", "") == "SOLVED";
  const double seconds = st.value("search_seconds", 0.0);
  const int64_t expanded = st.value("expanded", int64_t{0});
  const int64_t stored = st.value("stored_states", int64_t{0});
  const int64_t peak = st.value("peak_memory_bytes", int64_t{0});
  const double rate = seconds > 0 ? expanded / seconds : 0;
  return {{"instance", inst.name},
          {"engine", engine},
          {"mode", "cli"},
          {"batch", 0},  // the embedded planner's own
          {"outcome", answer.value("outcome", "")},
          {"solved", solved},
          {"valid", solved && answer.value("validated", false)},
          {"plan_length", answer.value("plan_length", int64_t{-1})},
          {"plans_found", answer.contains("plan_lengths_found")
                              ? static_cast<int64_t>(answer["plan_lengths_found"].size())
                              : 0},
          {"proven_optimal", answer.value("proven_optimal", false)},
          {"expanded", expanded},
          {"generated", st.value("generated", int64_t{0})},
          {"duplicates", st.value("duplicates", int64_t{0})},
          {"pruned_by_novelty", st.value("pruned_by_novelty", int64_t{0})},
          {"successor_calls", st.value("successor_calls", int64_t{0})},
          {"stored_states", stored},
          {"expansions_per_second", rate},
          {"search_seconds", seconds},
          {"cpu_seconds", seconds},
          {"expansions_per_cpu_second", rate},
          {"process_cpu_seconds", wall},
          {"process_wall_seconds", wall},
          {"expansions_per_process_cpu_second", wall > 0 ? expanded / wall : 0},
          {"peak_memory_bytes", peak},
          {"bytes_per_state", stored > 0 ? static_cast<double>(peak) / stored : 0}};
}

void PrintRow(const nlohmann::json& row, const nlohmann::json* in_process) {
  const bool solved = row["solved"].get<bool>();
  std::string ratio = "";
  if (in_process != nullptr && row.contains("remote_vs_in_process")) {
    ratio = absl::StrFormat("%.2f/%.2f", row["remote_vs_in_process"].get<double>(),
                            row["remote_vs_in_process_cpu"].get<double>());
  }
  if (row.contains("ours_vs_fd")) {
    ratio = absl::StrFormat("fd x%.2f", row["ours_vs_fd"].get<double>());
  }
  std::printf(
      "%-34s %-14s %-7s %-16s %6s %10lld %9.0f %9.0f %8.3f %8.3f %9.3f %8.1f %7.1f %5s %9s\n",
      row["instance"].get<std::string>().c_str(), row["engine"].get<std::string>().c_str(),
      row["mode"].get<std::string>().c_str(), row["outcome"].get<std::string>().c_str(),
      solved ? absl::StrCat(row["plan_length"].get<int64_t>()).c_str() : "-",
      static_cast<long long>(row["expanded"].get<int64_t>()),
      row["expansions_per_second"].get<double>(), row["expansions_per_cpu_second"].get<double>(),
      row["search_seconds"].get<double>(), row["cpu_seconds"].get<double>(),
      row["process_cpu_seconds"].get<double>(), row["peak_memory_bytes"].get<int64_t>() / 1048576.0,
      row["bytes_per_state"].get<double>(),
      solved ? (row["valid"].get<bool>() ? "yes" : "NO") : "-", ratio.c_str());
  std::fflush(stdout);
}

// The instance group a coverage table column counts.
std::string GroupOf(const std::string& instance) {
  if (instance.rfind("gen-blocks", 0) == 0) return "generated Blocks 10-40";
  if (instance.rfind("gen-hanoi", 0) == 0) return "generated Hanoi 6-12";
  if (instance.rfind("pddlgym/blocks_medium/", 0) == 0) return "PDDLGym blocks_medium";
  if (instance.rfind("pddlgym/", 0) == 0) return "PDDLGym small";
  if (instance.rfind("viplan/", 0) == 0) return "ViPlan";
  return "other";
}

// A markdown table: per engine (ours in-process, Fast Downward's), per instance group, solved /
// instances, and the mean of plan length over the shortest any row found on the instance.
void WriteCoverageTable(const nlohmann::json& rows, const Flags& flags) {
  std::map<std::string, int64_t> shortest;
  std::vector<std::string> groups, engines;
  for (const auto& row : rows) {
    if (row["mode"] == "remote") continue;
    const std::string inst = row["instance"], group = GroupOf(inst), engine = row["engine"];
    if (std::find(groups.begin(), groups.end(), group) == groups.end()) groups.push_back(group);
    if (std::find(engines.begin(), engines.end(), engine) == engines.end())
      engines.push_back(engine);
    if (!row["valid"].get<bool>()) continue;
    const int64_t len = row["plan_length"];
    if (!shortest.contains(inst) || len < shortest[inst]) shortest[inst] = len;
  }
  std::ofstream out(flags.coverage_path);
  out << "| engine |";
  for (const std::string& g : groups) out << " " << g << " |";
  out << " plan length / shortest found |\n|---|";
  for (size_t i = 0; i < groups.size(); ++i) out << "---|";
  out << "---|\n";
  for (const std::string& engine : engines) {
    out << "| " << engine << " |";
    double ratio_sum = 0;
    int ratio_n = 0;
    for (const std::string& g : groups) {
      int solved = 0, total = 0;
      for (const auto& row : rows) {
        if (row["mode"] == "remote" || row["engine"] != engine || GroupOf(row["instance"]) != g)
          continue;
        ++total;
        if (!row["valid"].get<bool>()) continue;
        ++solved;
        const int64_t best = shortest[row["instance"].get<std::string>()];
        if (best > 0) {
          ratio_sum += static_cast<double>(row["plan_length"].get<int64_t>()) / best;
          ++ratio_n;
        }
      }
      out << " " << solved << " / " << total << " |";
    }
    out << absl::StrFormat(" %s |\n",
                           ratio_n > 0 ? absl::StrFormat("%.2f", ratio_sum / ratio_n) : "-");
  }
  out << "\n(" << absl::StrFormat("%.0f", flags.time_limit) << " s per search";
  if (flags.cpu_time_limit > 0) out << absl::StrFormat(", %.0f CPU s", flags.cpu_time_limit);
  out << "; Fast Downward rows: its own outcome, plans not replayed)\n";
}

int Main(int argc, char** argv) {
  Flags flags;
  if (!ParseFlags(argc, argv, flags)) {
    std::fprintf(stderr,
                 "usage: bench_search [--engines=a,b] [--instances=substr,...] "
                 "[--time-limit=S] [--cpu-time-limit=S] [--max-expansions=N] [--batch=N] "
                 "[--remote[=ADDRESS]] [--remote-batch=N] [--remote-in-flight=N] [--fd=PATH] "
                 "[--coverage-table=FILE] [--json=FILE] [--list]\n");
    return 2;
  }
  if (flags.engines.empty()) {
    for (const EngineInfo& e : ListEngines()) flags.engines.push_back(e.name);
  }
  std::vector<Instance> instances;
  for (Instance& inst : AllInstances()) {
    bool keep = flags.instances.empty();
    for (const std::string& s : flags.instances)
      keep = keep || inst.name.find(s) != std::string::npos;
    if (keep) instances.push_back(std::move(inst));
  }
  if (flags.list) {
    for (const Instance& i : instances) std::printf("%s\n", i.name.c_str());
    for (const EngineInfo& e : ListEngines())
      std::printf("engine %s: %s\n", e.name.c_str(), e.description.c_str());
    return 0;
  }
  flags.fd = FdPath(flags.fd);
  if (flags.fd.empty()) {
    std::fprintf(stderr,
                 "Fast Downward not given (--fd=PATH or $FAST_DOWNWARD): its rows are skipped\n");
  }
  const size_t batch = flags.batch;
  // Mode name -> successor source, in name order: "local" runs first, so remote rows can refer
  // to it.
  std::map<std::string, SuccessorSource> sources;  // "local" < "remote"
  sources["local"] =
      [batch](const TaskSpec&, const std::shared_ptr<const sim::WorldTask>& task,
              const CancellationFlag*) -> absl::StatusOr<std::unique_ptr<SuccessorGenerator>> {
    return std::unique_ptr<SuccessorGenerator>(
        std::make_unique<sim::LocalSuccessorGenerator>(task, Deadline::Infinite(), nullptr, batch));
  };
#ifdef SYMBOLIZER_BENCH_REMOTE
  // A real simulator server on a loopback port of this process (the planner and grounder that
  // EmbeddedServices also starts stay idle), reached through RemoteSimulator's Expand RPCs.
  std::unique_ptr<server::EmbeddedServices> services;
  std::unique_ptr<client::RemoteSimulator> remote;
  if (flags.remote) {
    std::string address = flags.remote_address;
    if (address.empty()) {
      auto started = server::EmbeddedServices::Start(server::EmbeddedOptions());
      if (!started.ok()) {
        std::fprintf(stderr, "cannot start the simulator service: %s\n",
                     std::string(started.status().message()).c_str());
        return 1;
      }
      services = std::move(*started);
      address = services->simulator_address();
    }
    client::RemoteSimulatorOptions remote_options;
    remote_options.batch_size = flags.remote_batch;
    if (flags.remote_in_flight > 0) remote_options.max_in_flight = flags.remote_in_flight;
    auto connected = client::RemoteSimulator::Connect({address}, remote_options);
    if (!connected.ok()) {
      std::fprintf(stderr, "%s\n", std::string(connected.status().message()).c_str());
      return 1;
    }
    remote = std::move(*connected);
    const double time_limit = flags.time_limit;
    sources["remote"] = [&remote, time_limit](const TaskSpec& spec,
                                              const std::shared_ptr<const sim::WorldTask>&,
                                              const CancellationFlag* cancel) {
      // The RPC deadline outlives the search's own time budget, which ends it first.
      return remote->Successors(spec, Deadline::In(absl::Seconds(time_limit + 60)), cancel);
    };
  }
#else
  if (flags.remote) {
    std::fprintf(stderr, "--remote needs a build with SYMBOLIZER_WITH_GRPC\n");
    return 2;
  }
#endif

  std::printf("%-34s %-14s %-7s %-16s %6s %10s %9s %9s %8s %8s %9s %8s %7s %5s %9s\n", "instance",
              "engine", "mode", "outcome", "plan", "expanded", "exp/s", "exp/cpu-s", "time_s",
              "cpu_s", "proc_cpu", "mem_MB", "B/state", "valid", "ratio w/c");
  nlohmann::json rows = nlohmann::json::array();
  for (const Instance& inst : instances) {
    TaskSpec spec;
    spec.world = "pddl";
    spec.domain_pddl = inst.domain;
    spec.problem_pddl = inst.problem;
    auto task = sim::PddlTask::Compile(spec);
    if (!task.ok()) {
      std::fprintf(stderr, "%s: %s\n", inst.name.c_str(),
                   std::string(task.status().message()).c_str());
      continue;
    }
    for (const std::string& engine : flags.engines) {
      if (FdSearchArgs(engine, flags.time_limit).has_value()) {  // a Fast Downward configuration
        if (flags.fd.empty()) continue;
        nlohmann::json row = FdRow(inst, engine, flags);
        if (row.is_null()) continue;
        PrintRow(row, nullptr);
        rows.push_back(std::move(row));
        continue;
      }
      nlohmann::json in_process;
      for (const auto& [mode, source] : sources) {
        nlohmann::json row = RunOne(inst, spec, *task, engine, mode, source, flags);
        if (row.is_null()) continue;
        const bool has_base = mode == "remote" && !in_process.is_null() &&
                              in_process["expansions_per_second"].get<double>() > 0;
        if (has_base) {
          // Per wall second, and per CPU second of the whole process (in remote mode that
          // includes the server's threads; the fair figure on a loaded machine).
          row["remote_vs_in_process"] = row["expansions_per_second"].get<double>() /
                                        in_process["expansions_per_second"].get<double>();
          const double base_cpu = in_process["expansions_per_process_cpu_second"].get<double>();
          row["remote_vs_in_process_cpu"] =
              base_cpu > 0 ? row["expansions_per_process_cpu_second"].get<double>() / base_cpu : 0;
          row["same_result_as_in_process"] = row["outcome"] == in_process["outcome"] &&
                                             row["plan_length"] == in_process["plan_length"] &&
                                             row["expanded"] == in_process["expanded"];
        }
        // gbfs and A* beside Fast Downward's same search: its row, then ours with the ratio of
        // our expansions per CPU second to its expansions per second.
        const std::string fd_twin = absl::StrCat("fd-", engine);
        double fd_rate = 0;
        nlohmann::json fd_bytes = nullptr;
        if (mode == "local" && !flags.fd.empty() && (engine == "gbfs" || engine == "astar")) {
          nlohmann::json fd = FdRow(inst, fd_twin, flags);
          if (!fd.is_null()) {
            PrintRow(fd, nullptr);
            fd_rate = fd["expansions_per_second"].get<double>();
            fd_bytes = fd["bytes_per_state"];
            rows.push_back(std::move(fd));
          }
        }
        auto beside_fd = [&](nlohmann::json& r, const char* rate_key) {
          if (fd_rate > 0) r["ours_vs_fd"] = r[rate_key].get<double>() / fd_rate;
          if (!fd_bytes.is_null()) r["fd_bytes_per_state"] = fd_bytes;
        };
        beside_fd(row, "expansions_per_cpu_second");
        PrintRow(row, has_base ? &in_process : nullptr);
        if (mode == "local") in_process = row;
        rows.push_back(std::move(row));
        if (mode == "local" && !flags.cli.empty()) {
          nlohmann::json cli = CliRow(inst, engine, flags);
          if (!cli.is_null()) {
            beside_fd(cli, "expansions_per_second");
            PrintRow(cli, nullptr);
            rows.push_back(std::move(cli));
          }
        }
      }
    }
  }
  if (!flags.coverage_path.empty()) WriteCoverageTable(rows, flags);
  // Coverage per engine and mode.
  std::printf("\ncoverage (solved and validated / instances):\n");
  sources["fd"] = nullptr;   // Fast Downward's rows, when it ran
  sources["cli"] = nullptr;  // symbolizer plan's rows, with --cli
  for (const auto& [mode, source] : sources) {
    for (const std::string& engine : flags.engines) {
      int solved = 0, total = 0;
      for (const auto& row : rows) {
        if (row["engine"] != engine || row["mode"] != mode) continue;
        ++total;
        solved += row["valid"].get<bool>();
      }
      if (total == 0) continue;
      std::printf("  %-7s %-13s %d / %d\n", mode.c_str(), engine.c_str(), solved, total);
    }
  }
  if (flags.remote) {
    // Median remote / in-process expansions-per-second ratios over the rows that have both.
    for (const char* key : {"remote_vs_in_process", "remote_vs_in_process_cpu"}) {
      std::vector<double> ratios;
      for (const auto& row : rows) {
        if (row.contains(key)) ratios.push_back(row[key]);
      }
      if (ratios.empty()) continue;
      std::sort(ratios.begin(), ratios.end());
      std::printf(
          "%s (expansions per %s second): median %.3f, min %.3f, max %.3f over %zu "
          "rows\n",
          key, std::string(key).ends_with("cpu") ? "process-CPU" : "wall",
          ratios[ratios.size() / 2], ratios.front(), ratios.back(), ratios.size());
    }
  }
  const std::string json = rows.dump(1);
  if (!flags.json_path.empty()) {
    std::ofstream out(flags.json_path);
    out << json << "\n";
  } else {
    std::printf("\n%s\n", json.c_str());
  }
  return 0;
}

}  // namespace
}  // namespace symbolizer::bench

int main(int argc, char** argv) { return symbolizer::bench::Main(argc, argv); }
