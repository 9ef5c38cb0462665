// bench_physics: successors per second per core of the physics worlds (bullet-blocks with
// 3/10/20/40 blocks, bullet-hanoi with 5/7/12/15 disks, kitchen), and render / encode time per
// image. A scene the world refuses is printed as "refused" with the world's message.
// Method: a seeded random walk collects up to 40 distinct states; each is expanded repeatedly on
// one thread for about `seconds` seconds in total; successors/s = successors / CPU time of that
// thread (per core, robust to a busy machine), wall-clock rate printed beside it. Render and
// encode times are CPU times too, 480x480, averaged over the walk's states.
// Usage: bench_physics [seconds_per_case=2]
#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "sim/bullet/bullet_worlds.h"
#include "sim/render3d/render3d.h"
#if HAVE_SYM_KITCHEN_WORLD
#include "sim/kitchen/kitchen_world.h"
#endif

namespace {

using symbolizer::ExpandResult;
using symbolizer::State;
using symbolizer::StateView;
using symbolizer::TaskSpec;
using symbolizer::sim::bullet::PhysicsTask;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// CPU time of the calling thread: "per core" figures that a busy machine does not distort.
double ThreadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

std::vector<State> WalkStates(const PhysicsTask& task, int count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<State> states = {task.info().initial};
  ExpandResult out;
  State s = task.info().initial;
  for (int k = 0; k < 4 * count && static_cast<int>(states.size()) < count; ++k) {
    StateView v = s.view();
    if (!task.Expand({&v, 1}, out).ok() || out.num_successors() == 0) break;
    s = State(out.successor(rng() % out.num_successors()));
    states.push_back(s);
  }
  return states;
}

struct Row {
  std::string name;
  double successors_per_s = 0;  // per CPU second of the benchmark thread
  double wall_successors_per_s = 0;
  double us_per_successor = 0;
  double render_ms = 0, png_ms = 0, jpeg_ms = 0;
  size_t png_bytes = 0;
};

Row Measure(const std::string& name, const PhysicsTask& task, double seconds) {
  Row row;
  row.name = name;
  std::vector<State> states = WalkStates(task, 40, 17);
  ExpandResult out;
  size_t successors = 0;
  auto start = Clock::now();
  double cpu0 = ThreadCpuSeconds();
  double elapsed = 0;
  while (elapsed < seconds) {
    for (const State& s : states) {
      StateView v = s.view();
      if (!task.Expand({&v, 1}, out).ok()) {
        std::fprintf(stderr, "%s: Expand failed\n", name.c_str());
        std::exit(1);
      }
      successors += out.num_successors();
    }
    elapsed = Seconds(Clock::now() - start);
  }
  double cpu = ThreadCpuSeconds() - cpu0;
  row.successors_per_s = successors / cpu;
  row.wall_successors_per_s = successors / elapsed;
  row.us_per_successor = 1e6 * cpu / successors;
  // Render and encode at the default 480x480, averaged over the walk's states.
  const int reps = 10;
  double render = 0, png = 0, jpeg = 0;
  int n = 0;
  for (int r = 0; r < reps; ++r) {
    for (size_t i = 0; i < states.size(); i += 8, ++n) {
      double t0 = ThreadCpuSeconds();
      auto img = task.RenderImage(states[i].view(), 0, 0);
      double t1 = ThreadCpuSeconds();
      auto p = symbolizer::sim::render3d::Encode(*img, "png");
      double t2 = ThreadCpuSeconds();
      auto j = symbolizer::sim::render3d::Encode(*img, "jpeg");
      double t3 = ThreadCpuSeconds();
      render += t1 - t0;
      png += t2 - t1;
      jpeg += t3 - t2;
      row.png_bytes = p->bytes.size();
      (void)j;
    }
  }
  row.render_ms = 1e3 * render / n;
  row.png_ms = 1e3 * png / n;
  row.jpeg_ms = 1e3 * jpeg / n;
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = argc > 1 ? std::atof(argv[1]) : 2.0;
  namespace bullet = symbolizer::sim::bullet;
  std::vector<Row> rows;
  auto run = [&](const std::string& name, absl::StatusOr<std::shared_ptr<const PhysicsTask>> task) {
    if (!task.ok()) {
      std::printf("%-18s refused: %s\n", name.c_str(),
                  std::string(task.status().message()).c_str());
      std::fflush(stdout);
      return;
    }
    rows.push_back(Measure(name, **task, seconds));
    const Row& r = rows.back();
    std::printf(
        "%-18s %8.0f succ/cpu-s %8.0f succ/wall-s %7.1f us/succ | render %5.2f ms  png %5.2f ms "
        "(%zu B)  jpeg %5.2f ms\n",
        r.name.c_str(), r.successors_per_s, r.wall_successors_per_s, r.us_per_successor,
        r.render_ms, r.png_ms, r.png_bytes, r.jpeg_ms);
    std::fflush(stdout);
  };
  // Rows are blocks/towers: 40 blocks in towers of 10, and in two towers of 20.
  for (auto [n, towers] :
       {std::pair{3, 2}, std::pair{10, 4}, std::pair{20, 6}, std::pair{40, 4}, std::pair{40, 2}}) {
    run("bullet-blocks/" + std::to_string(n) + "/" + std::to_string(towers),
        bullet::CompileBulletBlocks(
            TaskSpec{"bullet-blocks", "", bullet::BlocksProblem(n, towers), "{}"}));
  }
  for (int d : {5, 7, 12, 15}) {
    run("bullet-hanoi/" + std::to_string(d),
        bullet::CompileBulletHanoi(TaskSpec{"bullet-hanoi", "", bullet::HanoiProblem(d), "{}"}));
  }
#if HAVE_SYM_KITCHEN_WORLD
  for (const TaskSpec& spec : symbolizer::sim::kitchen::KitchenExamples()) {
    run("kitchen/" + std::to_string(rows.size()), symbolizer::sim::kitchen::CompileKitchen(spec));
    break;
  }
#endif
  std::printf("\n{\"bench\": \"bench_physics\", \"rows\": [");
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    std::printf(
        "%s{\"case\": \"%s\", \"successors_per_cpu_s\": %.0f, \"successors_per_wall_s\": %.0f, "
        "\"render_ms\": %.3f, \"png_ms\": %.3f, \"jpeg_ms\": %.3f}",
        i ? ", " : "", r.name.c_str(), r.successors_per_s, r.wall_successors_per_s, r.render_ms,
        r.png_ms, r.jpeg_ms);
  }
  std::printf("]}\n");
  return 0;
}
