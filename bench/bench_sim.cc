// bench_sim: how fast every registered world is. For each world and size: successors per CPU
// second of one core (Expand over the states of a seeded random walk, batches of 16), and the
// time of one Render (drawing plus encoding) at the default size; then the 480x480 sprite
// blocks image split into draw, PNG (levels 1 and 3) and JPEG encode. Prints a table and, with
// --json=FILE, the same figures as JSON.
//
//   bench_sim [--min_time=0.5] [--filter=SUBSTRING] [--json=FILE]
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "core/image/image_codec.h"
#include "core/util/rng.h"
#include "sim/sprite/pddlgym_problems.h"
#include "sim/sprite/sprite_renderers.h"
#include "sim/world/world.h"
#ifdef SYMBOLIZER_HAVE_GENERATORS
#include "sim/generators/instance_generators.h"
#endif

namespace symbolizer::sim {
namespace {

double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Seconds of CPU per call of `fn`, repeated until `min_time` seconds have passed (at least 3).
double TimePerCall(double min_time, const std::function<void()>& fn) {
  const double start = CpuSeconds();
  int calls = 0;
  double elapsed = 0;
  do {
    fn();
    ++calls;
    elapsed = CpuSeconds() - start;
  } while (elapsed < min_time || calls < 3);
  return elapsed / calls;
}

std::string BlocksProblemText(int n) {
#ifdef SYMBOLIZER_HAVE_GENERATORS
  if (auto text = GenerateBlocksProblem(n, 42); text.ok()) return *text;
#endif
  return sprite::BlocksProblem(sprite::LetterNames(n), 42, absl::StrCat("blocks_", n));
}

std::string HanoiProblemText(int n) {
#ifdef SYMBOLIZER_HAVE_GENERATORS
  if (auto text = GenerateHanoiProblem(n); text.ok()) return *text;
#endif
  std::vector<std::string> discs;
  for (int i = 1; i <= n; ++i) discs.push_back(absl::StrCat("d", i));
  return sprite::HanoiProblem({"peg1", "peg2", "peg3"}, discs, absl::StrCat("hanoi_", n));
}

struct Case {
  std::string world, label;
  TaskSpec spec;
};

std::vector<Case> Cases(const WorldRegistry& registry) {
  std::vector<Case> cases;
  for (const WorldEntry* entry : registry.List()) {
    const std::string& name = entry->name;
    const bool blocks = absl::StrContains(name, "blocks") && !absl::StartsWith(name, "viplan");
    const bool hanoi = absl::StrContains(name, "hanoi");
    if (blocks || name == "pddl") {
      for (int n : {5, 10, 20}) {
        cases.push_back(
            {name, absl::StrCat("blocks ", n),
             TaskSpec{name, std::string(sprite::PddlgymBlocksDomain()), BlocksProblemText(n), ""}});
      }
    }
    if (hanoi || name == "pddl") {
      for (int n : {5, 7, 9}) {
        cases.push_back(
            {name, absl::StrCat("hanoi ", n),
             TaskSpec{name, std::string(sprite::PddlgymHanoiDomain()), HanoiProblemText(n), ""}});
      }
    }
    if (!blocks && !hanoi && name != "pddl" && entry->examples) {
      std::vector<TaskSpec> examples = entry->examples();
      for (size_t i = 0; i < std::min<size_t>(examples.size(), 2); ++i) {
        cases.push_back({name, absl::StrCat("example ", i), examples[i]});
      }
    }
  }
  return cases;
}

}  // namespace
}  // namespace symbolizer::sim

int main(int argc, char** argv) {
  using namespace symbolizer;
  using namespace symbolizer::sim;
  double min_time = 0.5;
  std::string filter, json_path;
  for (int i = 1; i < argc; ++i) {
    const absl::string_view arg = argv[i];
    if (absl::StartsWith(arg, "--min_time=")) {
      if (!absl::SimpleAtod(arg.substr(11), &min_time)) min_time = 0.5;
    } else if (absl::StartsWith(arg, "--filter=")) {
      filter = std::string(arg.substr(9));
    } else if (absl::StartsWith(arg, "--json=")) {
      json_path = std::string(arg.substr(7));
    } else {
      std::fprintf(stderr, "usage: bench_sim [--min_time=S] [--filter=SUBSTRING] [--json=FILE]\n");
      return 2;
    }
  }
  WorldRegistry registry;
  RegisterBuiltinWorlds(registry);
  nlohmann::json report = nlohmann::json::array();
  std::printf("%-20s %-11s %7s %7s %14s %12s %10s\n", "world", "size", "atoms", "actions",
              "succ/s/core", "us/expand", "render ms");
  for (const Case& c : Cases(registry)) {
    if (!filter.empty() && !absl::StrContains(absl::StrCat(c.world, " ", c.label), filter))
      continue;
    auto world = registry.Find(c.world);
    if (!world.ok()) continue;
    auto compiled = (*world)->Compile(c.spec);
    if (!compiled.ok()) {
      std::printf("%-20s %-11s skipped: %s\n", c.world.c_str(), c.label.c_str(),
                  std::string(compiled.status().message().substr(0, 80)).c_str());
      continue;
    }
    const WorldTask& task = **compiled;
    // States of a seeded random walk (restarting from the initial state at dead ends).
    std::vector<State> states{task.info().initial};
    SplitMix64 rng(7);
    ExpandResult out;
    while (states.size() < 64) {
      const StateView v = states.back().view();
      if (!task.Expand(absl::MakeConstSpan(&v, 1), out).ok()) break;
      states.push_back(out.num_successors() == 0
                           ? task.info().initial
                           : State(out.successor(rng.Below(out.num_successors()))));
    }
    std::vector<StateView> views;
    for (const State& s : states) views.push_back(s.view());
    constexpr size_t kBatch = 16;
    size_t next = 0, successors = 0, expanded = 0;
    const double per_batch = TimePerCall(min_time, [&] {
      const size_t begin = next % views.size();
      const size_t n = std::min(kBatch, views.size() - begin);
      if (task.Expand(absl::MakeConstSpan(views.data() + begin, n), out).ok()) {
        successors += out.num_successors();
        expanded += n;
      }
      next += n;
    });
    const double calls = std::max(1.0, static_cast<double>(expanded) / kBatch);
    const double seconds = per_batch * calls;
    const double succ_per_s = static_cast<double>(successors) / seconds;
    const double us_per_expand = 1e6 * seconds / static_cast<double>(std::max<size_t>(expanded, 1));
    double render_ms = -1;
    auto obs = task.Render(states.back().view(), RenderOptions{});
    if (obs.ok()) {
      render_ms = 1e3 * TimePerCall(std::min(min_time, 0.3), [&] {
                    (void)task.Render(states.back().view(), RenderOptions{});
                  });
    }
    std::printf(
        "%-20s %-11s %7zu %7zu %14.0f %12.2f %10s\n", c.world.c_str(), c.label.c_str(),
        task.info().atoms.size(), task.info().actions.size(), succ_per_s, us_per_expand,
        render_ms < 0 ? "-" : absl::StrCat(static_cast<int>(render_ms * 100) / 100.0).c_str());
    std::fflush(stdout);
    report.push_back(
        {{"world", c.world},
         {"size", c.label},
         {"atoms", task.info().atoms.size()},
         {"actions", task.info().actions.size()},
         {"successors_per_cpu_second", succ_per_s},
         {"us_per_expand", us_per_expand},
         {"render_ms", render_ms},
         {"observation", obs.ok() ? (obs->has_image() ? obs->mime_type : "text") : "none"}});
  }

  // The 480x480 sprite image, split into drawing and encoding.
  const auto problem = BlocksProblemText(10);
  auto sprite = registry.Find("sprite-blocks");
  if (sprite.ok()) {
    auto task = (*sprite)->Compile(TaskSpec{"sprite-blocks", "", problem, ""});
    if (task.ok()) {
      const std::vector<Atom> atoms = (*task)->GroundTruth((*task)->info().initial.view());
      const auto& info = (*task)->info();
      const sprite::BlocksStyle style =
          sprite::MakeBlocksStyle(info.vocabulary, info.objects, atoms);
      cv::Mat image;
      const double draw =
          TimePerCall(0.3, [&] { image = sprite::RenderBlocks(style, atoms, cv::Size(480, 480)); });
      size_t png1_bytes = 0, png3_bytes = 0, jpeg_bytes = 0;
      const double png1 = TimePerCall(0.3, [&] {
        png1_bytes = image::EncodeImage(image, image::ImageFormat::kPng, {1, 92})->size();
      });
      const double png3 = TimePerCall(0.3, [&] {
        png3_bytes = image::EncodeImage(image, image::ImageFormat::kPng, {3, 92})->size();
      });
      const double jpeg = TimePerCall(0.3, [&] {
        jpeg_bytes = image::EncodeImage(image, image::ImageFormat::kJpeg, {1, 92})->size();
      });
      std::printf(
          "\nsprite-blocks 480x480 (10 blocks): draw %.3f ms, PNG level 1 %.3f ms (%zu B), "
          "PNG level 3 %.3f ms (%zu B), JPEG q92 %.3f ms (%zu B); draw + PNG-1 %.3f ms\n",
          1e3 * draw, 1e3 * png1, png1_bytes, 1e3 * png3, png3_bytes, 1e3 * jpeg, jpeg_bytes,
          1e3 * (draw + png1));
      report.push_back({{"image", "sprite-blocks 480x480"},
                        {"draw_ms", 1e3 * draw},
                        {"png1_ms", 1e3 * png1},
                        {"png3_ms", 1e3 * png3},
                        {"jpeg_ms", 1e3 * jpeg},
                        {"png1_bytes", png1_bytes},
                        {"png3_bytes", png3_bytes},
                        {"jpeg_bytes", jpeg_bytes}});
    }
  }
  if (!json_path.empty()) {
    std::ofstream(json_path) << report.dump(2) << "\n";
    std::printf("wrote %s\n", json_path.c_str());
  }
  return 0;
}
