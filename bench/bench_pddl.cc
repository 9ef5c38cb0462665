// Successors per second per core of PddlTask::Expand on generated N-block Blocksworld states
// (sim/data/pddl/blocks.pddl: 4 operators, and ViPlan's single conditional-effect operator over
// columns), and the time to compile (parse + ground) each task. States come from a seeded random
// walk from init.
//
// Times are this thread's CPU time, so the figures are per core even on a busy machine.
//
//   bench_pddl [--seconds=S] [--seed=N]
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "sim/pddl/pddl_world.h"
#include "sim/sym_sim_data.h"

namespace symbolizer::sim {
namespace {

// This thread's CPU time in seconds: "per core" figures stay meaningful on a loaded machine.
double CpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

// Blocks b0..b{n-1} in random towers (seeded); the goal is one tower.
std::string BlocksProblem(int n, std::mt19937& rng) {
  std::string objects, init = "(handempty)", goal;
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  for (int i = 0; i < n; ++i) {
    absl::StrAppend(&objects, " b", i);
    bool bottom = i == 0 || rng() % 3 == 0;
    if (bottom) {
      absl::StrAppend(&init, " (ontable b", order[i], ")");
    } else {
      absl::StrAppend(&init, " (on b", order[i], " b", order[i - 1], ")");
    }
    bool top = i == n - 1 || false;
    if (!top) {
      // Clear unless the next block goes on top (decided when it is placed); fixed below.
    }
    if (i > 0) absl::StrAppend(&goal, " (on b", i, " b", i - 1, ")");
  }
  // A block is clear when nothing is on it: recompute from the placement.
  std::string clear;
  std::vector<bool> covered(n, false);
  for (size_t pos = 0; (pos = init.find("(on ", pos)) != std::string::npos; ++pos) {
    size_t second = init.find(" b", pos + 5);
    covered[std::atoi(init.c_str() + second + 2)] = true;
  }
  for (int i = 0; i < n; ++i) {
    if (!covered[i]) absl::StrAppend(&clear, " (clear b", i, ")");
  }
  return absl::StrCat("(define (problem bw", n, ") (:domain blocks) (:objects", objects,
                      " - block) (:init ", init, clear, ") (:goal (and", goal, ")))");
}

// n blocks spread over n/2 columns, one per column initially; goal: b1 on b0.
std::string ColumnsProblem(int n) {
  int columns = std::max(2, n / 2);
  std::string objects, cols, init, goal = "(on b1 b0)";
  for (int i = 0; i < n; ++i) absl::StrAppend(&objects, " b", i);
  for (int c = 0; c < columns; ++c) absl::StrAppend(&cols, " c", c);
  for (int i = 0; i < n; ++i) {
    absl::StrAppend(&init, " (incolumn b", i, " c", i % columns, ")");
    if (i + columns < n) {
      absl::StrAppend(&init, " (on b", i + columns, " b", i, ")");
    } else {
      absl::StrAppend(&init, " (clear b", i, ")");
    }
  }
  for (int c = 1; c < columns; ++c) absl::StrAppend(&init, " (rightof c", c, " c", c - 1, ")");
  return absl::StrCat("(define (problem cols", n, ") (:domain blocksworld) (:objects", objects,
                      " - block", cols, " - column) (:init", init, ") (:goal (and ", goal, ")))");
}

struct Row {
  std::string name;
  size_t atoms = 0, actions = 0;
  double compile_ms = 0;
  double branching = 0;
  double successors_per_s = 0;
};

Row Measure(const std::string& name, const std::string& domain, const std::string& problem,
            double seconds, std::mt19937& rng) {
  Row row;
  row.name = name;
  double t0 = CpuSeconds();
  auto task = PddlTask::Compile(TaskSpec{"pddl", domain, problem, ""});
  double t1 = CpuSeconds();
  if (!task.ok()) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), std::string(task.status().message()).c_str());
    std::exit(1);
  }
  row.compile_ms = (t1 - t0) * 1e3;
  const TaskInfo& info = (*task)->info();
  row.atoms = info.atoms.size();
  row.actions = info.actions.size();

  // 4096 states from a random walk.
  std::vector<State> states;
  State s = info.initial;
  while (states.size() < 4096) {
    states.push_back(s);
    std::vector<ActionId> app = (*task)->ApplicableActions(s.view());
    if (app.empty()) break;
    s = **(*task)->Step(s.view(), app[rng() % app.size()]);
  }
  std::vector<StateView> views;
  for (const State& st : states) views.push_back(st.view());

  ExpandResult out;
  constexpr size_t kBatch = 64;
  size_t successors = 0, parents = 0;
  double start = CpuSeconds();
  double elapsed = 0;
  for (size_t round = 0; elapsed < seconds; ++round) {
    size_t first = (round * kBatch) % views.size();
    size_t count = std::min(kBatch, views.size() - first);
    absl::Status st =
        (*task)->Expand(absl::Span<const StateView>(views.data() + first, count), out);
    if (!st.ok()) std::exit(1);
    successors += out.num_successors();
    parents += count;
    if (round % 64 == 0) {
      elapsed = CpuSeconds() - start;
    }
  }
  elapsed = CpuSeconds() - start;
  row.successors_per_s = successors / elapsed;
  row.branching = static_cast<double>(successors) / parents;
  return row;
}

}  // namespace
}  // namespace symbolizer::sim

int main(int argc, char** argv) {
  double seconds = 1.0;
  unsigned seed = 7;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a.rfind("--seconds=", 0) == 0)
      seconds = std::atof(a.c_str() + 10);
    else if (a.rfind("--seed=", 0) == 0)
      seed = static_cast<unsigned>(std::atoi(a.c_str() + 7));
    else {
      std::fprintf(stderr, "usage: bench_pddl [--seconds=S] [--seed=N]\n");
      return 2;
    }
  }
  using symbolizer::sim::Measure;
  std::mt19937 rng(seed);
  std::vector<symbolizer::sim::Row> rows;
  for (int n : {10, 20, 40}) {
    std::string problem = symbolizer::sim::BlocksProblem(n, rng);
    rows.push_back(Measure(absl::StrCat("blocksworld-4op-", n),
                           std::string(symbolizer::sim::data::EmbeddedFile("pddl/blocks.pddl")),
                           problem, seconds, rng));
  }
  for (int n : {10, 20, 40}) {
    rows.push_back(
        Measure(absl::StrCat("viplan-columns-", n),
                std::string(symbolizer::sim::data::EmbeddedFile("viplan/blocksworld/domain.pddl")),
                symbolizer::sim::ColumnsProblem(n), seconds, rng));
  }
  std::printf("%-22s %7s %8s %11s %9s %16s\n", "task", "atoms", "actions", "compile_ms", "branch",
              "successors/s/core");
  for (const auto& r : rows) {
    std::printf("%-22s %7zu %8zu %11.2f %9.2f %16.3e\n", r.name.c_str(), r.atoms, r.actions,
                r.compile_ms, r.branching, r.successors_per_s);
  }
  std::printf("{\"bench\":\"pddl\",\"rows\":[");
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    std::printf(
        "%s{\"task\":\"%s\",\"atoms\":%zu,\"actions\":%zu,\"compile_ms\":%.3f,"
        "\"branching\":%.3f,\"successors_per_s\":%.0f}",
        i ? "," : "", r.name.c_str(), r.atoms, r.actions, r.compile_ms, r.branching,
        r.successors_per_s);
  }
  std::printf("]}\n");
  return 0;
}
