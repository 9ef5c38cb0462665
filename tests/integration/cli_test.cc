// The `symbolizer` binary as a user runs it: `plan --format json` (embedded and against a
// planner address), text output, exit codes 0 / 1 / 2, PDDL errors naming the real file,
// progress lines on stderr, and plan pictures (PNG strip, animated GIF decoded by giflib).
#include <gif_lib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "core/image/image_codec.h"
#include "core/util/build_info.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "server/embedded/embedded_services.h"
#include "tests/testing/command.h"
#include "tests/testing/test_files.h"

namespace symbolizer {
namespace {

using ::testing::HasSubstr;

const std::string kData = std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/";
const std::string kCli = std::string(SYMBOLIZER_BINARY_DIR) + "/client/symbolizer";

using CliRun = CommandRun;

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/cli_test_" + std::to_string(getpid()) + "_" + name;
}

CliRun Symbolizer(const std::string& args) { return RunCommand(kCli + " " + args); }

std::string Blocks(const std::string& problem) {
  return "--domain " + kData + "blocks.pddl --problem " + kData + "blocks/" + problem;
}

void ExpectSolvedJson(const CliRun& run) {
  ASSERT_EQ(run.exit_code, 0) << run.err;
  nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << run.out;
  EXPECT_EQ(j.value("outcome", ""), "SOLVED");
  EXPECT_TRUE(j.value("validated", false));
  ASSERT_TRUE(j.contains("plan") && j["plan"].is_array());
  ASSERT_FALSE(j["plan"].empty());
  for (const auto& step : j["plan"]) {
    ASSERT_TRUE(step.is_string());
    EXPECT_EQ(step.get<std::string>().front(), '(');
    EXPECT_EQ(step.get<std::string>().back(), ')');
  }
  ASSERT_TRUE(j.contains("stats") && j["stats"].is_object());
  EXPECT_GT(j["stats"].value("expanded", 0), 0);
  EXPECT_GT(j["stats"].value("generated", 0), 0);
  EXPECT_TRUE(j["stats"].contains("search_seconds"));
}

TEST(CliTest, PlanJsonEmbedded) {
  ExpectSolvedJson(Symbolizer("plan " + Blocks("problem1.pddl") + " --format json"));
}

TEST(CliTest, PlanJsonThroughAPlannerAddress) {
  absl::StatusOr<std::unique_ptr<server::EmbeddedServices>> services =
      server::EmbeddedServices::Start(server::EmbeddedOptions());
  ASSERT_TRUE(services.ok()) << services.status();
  CliRun run = Symbolizer("plan " + Blocks("problem3.pddl") + " --format=json --planner " +
                          (*services)->planner_address() + " --progress");
  ExpectSolvedJson(run);
  nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
  EXPECT_EQ(j.value("planner", ""), (*services)->planner_address());
}

TEST(CliTest, PlanWithLocalPlannerAndRemoteSimulatorAndGrounder) {
  absl::StatusOr<std::unique_ptr<server::EmbeddedServices>> services =
      server::EmbeddedServices::Start(server::EmbeddedOptions());
  ASSERT_TRUE(services.ok()) << services.status();
  const std::string sim = (*services)->simulator_address();
  ExpectSolvedJson(Symbolizer("plan " + Blocks("problem1.pddl") + " --format json --sim " + sim +
                              " --sim " + sim + " --grounder " + (*services)->grounder_address()));
  // A simulator nobody listens on is an error (exit 2), not a hang.
  CliRun dead =
      Symbolizer("plan " + Blocks("problem1.pddl") +
                 " --sim 127.0.0.1:1 --deadline 20 --grounder " + (*services)->grounder_address());
  EXPECT_EQ(dead.exit_code, 2);
  EXPECT_THAT(dead.err, HasSubstr("UNAVAILABLE"));
}

TEST(CliTest, GoalTextTheOracleCannotReadIsABadArgument) {
  // The default (oracle) grounder knows only the problem's own goal: planning that goal instead
  // of the text would be a silent wrong answer.
  CliRun run = Symbolizer("plan " + Blocks("problem1.pddl") + " --goal 'put a on the table'");
  EXPECT_EQ(run.exit_code, 2) << run.out;
  EXPECT_THAT(run.err, HasSubstr("INVALID_ARGUMENT"));
  EXPECT_THAT(run.err, HasSubstr("cannot ground goal text"));
  EXPECT_THAT(run.err, HasSubstr("vlm backend"));
}

TEST(CliTest, TaskWithoutGroundActionsIsUnsolvableWithAWarning) {
  // The only action takes a robot; the problem has none: nothing can ever happen.
  const std::string domain = TempPath("robotless-domain.pddl");
  const std::string problem = TempPath("robotless-problem.pddl");
  std::ofstream(domain)
      << "(define (domain d) (:requirements :typing :negative-preconditions)\n"
         "  (:types block robot) (:predicates (on ?b - block) (held ?r - robot))\n"
         "  (:action grab :parameters (?r - robot) :precondition (not (held ?r))\n"
         "    :effect (held ?r)))\n";
  std::ofstream(problem) << "(define (problem p) (:domain d) (:objects a - block)\n"
                            "  (:init (on a)) (:goal (not (on a))))\n";
  CliRun run = Symbolizer("plan --domain " + domain + " --problem " + problem);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_THAT(run.out, HasSubstr("outcome: UNSOLVABLE"));
  EXPECT_THAT(run.out, HasSubstr("warning: the task has no ground actions"));
  CliRun json = Symbolizer("plan --format json --domain " + domain + " --problem " + problem);
  nlohmann::json j = nlohmann::json::parse(json.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << json.out;
  ASSERT_EQ(j["warnings"].size(), 1u);
}

TEST(CliTest, VersionSaysTheBuildType) {
  CliRun run = Symbolizer("--version");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out,
              HasSubstr(std::string("symbolizer ") + kVersion + " (" + kBuildType + " build"));
  for (const char* server : {"symbolizer-planner", "symbolizer-sim", "symbolizer-grounder"}) {
    const std::string binary = std::string(SYMBOLIZER_BINARY_DIR) + "/server/" + server;
    FILE* pipe = popen((binary + " --version 2>&1").c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string out;
    char buffer[512];
    while (fgets(buffer, sizeof(buffer), pipe) != nullptr) out += buffer;
    pclose(pipe);
    EXPECT_THAT(out,
                HasSubstr(std::string(server) + " " + kVersion + " (" + kBuildType + " build"));
    EXPECT_EQ(out.find("Debug build (NDEBUG"), std::string::npos) << out;
  }
}

TEST(CliTest, PlanTextShowsOutcomePlanAndValidation) {
  CliRun run = Symbolizer("plan " + Blocks("problem1.pddl"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("outcome: SOLVED"));
  EXPECT_THAT(run.out, HasSubstr("   1. ("));
  EXPECT_THAT(run.out, HasSubstr("validated: yes"));
  EXPECT_THAT(run.out, HasSubstr("expanded"));
}

TEST(CliTest, BudgetExhaustedExitsOne) {
  CliRun run = Symbolizer("plan " + Blocks("problem5.pddl") + " --format json --max_expansions 1");
  EXPECT_EQ(run.exit_code, 1) << run.err;
  nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << run.out;
  EXPECT_EQ(j.value("outcome", ""), "BUDGET_EXHAUSTED");
  EXPECT_TRUE(j["plan"].empty());
}

TEST(CliTest, AMemoryBudgetBoundsTheSearch) {
  // blocks_medium/problem10: A* on goal count stores millions of states (gigabytes) without a
  // bound; with --max_memory_mb it stops at the budget, and the default engine answers with
  // the plan it had.
  const std::string files = "--domain " + kData + "blocks_medium.pddl --problem " + kData +
                            "blocks_medium/problem10.pddl --format json --max_memory_mb 64";
  constexpr int64_t kSlack = int64_t{16} << 20;  // the budget is checked with the clock
  CliRun astar = Symbolizer("plan " + files + " --engine astar");
  EXPECT_EQ(astar.exit_code, 1) << astar.err;
  nlohmann::json a = nlohmann::json::parse(astar.out, nullptr, false);
  ASSERT_FALSE(a.is_discarded()) << astar.out;
  EXPECT_EQ(a.value("outcome", ""), "BUDGET_EXHAUSTED");
  EXPECT_GT(a["stats"].value("peak_memory_bytes", int64_t{0}), int64_t{32} << 20);
  EXPECT_LE(a["stats"].value("peak_memory_bytes", int64_t{0}), (int64_t{64} << 20) + kSlack);
  CliRun anytime = Symbolizer("plan " + files);
  ExpectSolvedJson(anytime);
  nlohmann::json b = nlohmann::json::parse(anytime.out, nullptr, false);
  EXPECT_LE(b["stats"].value("peak_memory_bytes", int64_t{0}), (int64_t{64} << 20) + kSlack);
}

TEST(CliTest, MalformedPddlExitsTwoNamingTheFile) {
  const std::string domain = TempPath("broken_domain.pddl");
  {
    std::ofstream out(domain);
    out << "(define (domain blocks)\n  (:requirements :strips)\n  (:predicates (on ?x ?y)\n";
  }
  CliRun run = Symbolizer("plan --domain " + domain + " --problem " + kData +
                          "blocks/problem1.pddl --format json");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr(domain + ":"));
  EXPECT_TRUE(run.out.empty()) << run.out;
}

TEST(CliTest, BadInvocationsExitTwo) {
  EXPECT_EQ(Symbolizer("plan --problem " + kData + "blocks/problem1.pddl").exit_code, 2);
  EXPECT_EQ(Symbolizer("plan " + Blocks("problem1.pddl") + " --no_such_flag 3").exit_code, 2);
  EXPECT_EQ(Symbolizer("plan " + Blocks("problem1.pddl") + " --format yaml").exit_code, 2);
  EXPECT_EQ(Symbolizer("plan --domain /no/such/file.pddl --problem /no/such/p.pddl").exit_code, 2);
  CliRun world = Symbolizer("plan " + Blocks("problem1.pddl") + " --world no-such-world");
  EXPECT_EQ(world.exit_code, 2);
  EXPECT_THAT(world.err, HasSubstr("no-such-world"));
  EXPECT_EQ(Symbolizer("frobnicate").exit_code, 2);
  EXPECT_EQ(Symbolizer("").exit_code, 2);
}

TEST(CliTest, ListsEnginesAndWorlds) {
  CliRun engines = Symbolizer("engines");
  ASSERT_EQ(engines.exit_code, 0) << engines.err;
  EXPECT_THAT(engines.out, HasSubstr("symbolizer"));
  CliRun worlds = Symbolizer("worlds --format json");
  ASSERT_EQ(worlds.exit_code, 0) << worlds.err;
  nlohmann::json j = nlohmann::json::parse(worlds.out, nullptr, false);
  ASSERT_TRUE(j.is_array()) << worlds.out;
  bool has_pddl = false;
  for (const auto& w : j) has_pddl |= w.value("name", "") == "pddl";
  EXPECT_TRUE(has_pddl);
}

// The listings and the usages come from the registries: every provider the registry holds is
// listed and offered by `ground --help`, every grounding backend by `plan --help`.
TEST(CliTest, ListingsAndUsagesNameWhatTheRegistriesHold) {
  CliRun providers = Symbolizer("providers --format json");
  ASSERT_EQ(providers.exit_code, 0) << providers.err;
  nlohmann::json p = nlohmann::json::parse(providers.out, nullptr, false);
  ASSERT_TRUE(p.is_array()) << providers.out;
  std::vector<std::string> names;
  for (const auto& e : p) names.push_back(e.value("name", ""));
  EXPECT_THAT(names, ::testing::IsSupersetOf({"openai", "gemini", "gemini-openapi", "vllm",
                                              "llamacpp", "ollama", "mistral"}));
  CliRun ground = Symbolizer("ground --help");
  ASSERT_EQ(ground.exit_code, 0) << ground.err;
  EXPECT_THAT(ground.out, HasSubstr(absl::StrJoin(names, "|")));

  CliRun grounders = Symbolizer("grounders");
  ASSERT_EQ(grounders.exit_code, 0) << grounders.err;
  for (const char* backend : {"oracle", "noisy", "vlm"}) {
    EXPECT_THAT(grounders.out, HasSubstr(backend));
  }
  CliRun plan = Symbolizer("plan --help");
  EXPECT_THAT(plan.out, HasSubstr("--backend noisy|oracle|vlm"));
  // Engines and worlds list the options their schemas declare, the same from this binary and
  // over ListEngines / ListWorlds from running services.
  absl::StatusOr<std::unique_ptr<server::EmbeddedServices>> services =
      server::EmbeddedServices::Start(server::EmbeddedOptions());
  ASSERT_TRUE(services.ok()) << services.status();
  for (const auto& [local, remote, name, option] :
       std::vector<std::tuple<std::string, std::string, std::string, std::string>>{
           {"engines --format json",
            "engines --format json --planner " + (*services)->planner_address(), "bfws", "width"},
           {"worlds --format json",
            "worlds --format json --sim " + (*services)->simulator_address(), "bullet-blocks",
            "camera"}}) {
    CliRun here = Symbolizer(local);
    CliRun there = Symbolizer(remote);
    ASSERT_EQ(here.exit_code, 0) << here.err;
    ASSERT_EQ(there.exit_code, 0) << there.err;
    EXPECT_EQ(here.out, there.out);
    nlohmann::json listed = nlohmann::json::parse(here.out, nullptr, false);
    bool found = false;
    for (const auto& e : listed) {
      if (e.value("name", "") != name) continue;
      for (const auto& o : e["options"]) found |= o.value("name", "") == option;
    }
    EXPECT_TRUE(found) << name << " lists no option " << option << ": " << here.out;
  }
  CliRun bad = Symbolizer("providers --format xml");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--format must be text or json, not 'xml'"));
}

// `worlds --domain WORLD` prints the domain a world plans with when given none, the same from
// this binary and from a running simulator, and the text is a domain `plan --domain` accepts;
// `grounders --grounder ADDR` says what a running grounder uses, asked of it or of the planner
// that proxies it.
TEST(CliTest, BuiltInDomainsAndWhatARunningGrounderUses) {
  server::EmbeddedOptions options;
  options.grounder.backend = "noisy";
  options.grounder.noise.drop_atom_rate = 0.25;
  options.grounder.noise.seed = 9;
  absl::StatusOr<std::unique_ptr<server::EmbeddedServices>> services =
      server::EmbeddedServices::Start(options);
  ASSERT_TRUE(services.ok()) << services.status();

  CliRun here = Symbolizer("worlds --domain sprite-blocks");
  CliRun there =
      Symbolizer("worlds --domain sprite-blocks --sim " + (*services)->simulator_address());
  ASSERT_EQ(here.exit_code, 0) << here.err;
  ASSERT_EQ(there.exit_code, 0) << there.err;
  EXPECT_EQ(here.out, there.out);
  EXPECT_EQ(here.out, ReadTestFile(kData + "blocks.pddl"));
  const std::string domain = TempPath("sprite_blocks_domain.pddl");
  std::ofstream(domain) << here.out;
  ExpectSolvedJson(Symbolizer("plan --domain " + domain + " --problem " + kData +
                              "blocks/problem1.pddl --format json"));
  CliRun json = Symbolizer("worlds --domain kitchen --format json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  nlohmann::json k = nlohmann::json::parse(json.out, nullptr, false);
  EXPECT_EQ(k.value("name", ""), "kitchen");
  EXPECT_THAT(k.value("domain_pddl", ""), HasSubstr("(define (domain kitchen)"));
  CliRun none = Symbolizer("worlds --domain pddl");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_THAT(none.err, HasSubstr("world 'pddl' has no built-in domain"));
  CliRun unknown = Symbolizer("worlds --domain nowhere");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("unknown world 'nowhere'; known worlds: "));

  CliRun grounder = Symbolizer("grounders --grounder " + (*services)->grounder_address());
  CliRun proxied = Symbolizer("grounders --grounder " + (*services)->planner_address());
  ASSERT_EQ(grounder.exit_code, 0) << grounder.err;
  ASSERT_EQ(proxied.exit_code, 0) << proxied.err;
  EXPECT_EQ(grounder.out, proxied.out);
  EXPECT_THAT(grounder.out, HasSubstr("backend             noisy\n"));
  EXPECT_THAT(grounder.out, HasSubstr("drop_atom_rate      0.25\n"));
  EXPECT_THAT(grounder.out, HasSubstr("noise_seed          9\n"));
  CliRun described =
      Symbolizer("grounders --format json --grounder " + (*services)->planner_address());
  ASSERT_EQ(described.exit_code, 0) << described.err;
  nlohmann::json g = nlohmann::json::parse(described.out, nullptr, false);
  EXPECT_EQ(g.value("backend", ""), "noisy");
  EXPECT_EQ(g.value("drop_atom_rate", 0.0), 0.25);
  EXPECT_EQ(g.value("noise_seed", 0), 9);
  EXPECT_EQ(g.value("model", "?"), "");
  CliRun down = Symbolizer("grounders --deadline 5 --grounder 127.0.0.1:1");
  EXPECT_EQ(down.exit_code, 2);
  EXPECT_THAT(down.err, HasSubstr("symbolizer grounders: "));
}

std::vector<std::string> ProgressLines(const std::string& err) {
  std::vector<std::string> lines;
  for (absl::string_view line : absl::StrSplit(err, '\n')) {
    if (absl::StartsWith(line, "progress: expanded ")) lines.emplace_back(line);
  }
  return lines;
}

// A search that outlasts several progress intervals on a non-terminal stderr prints plain
// progress lines ending with the final counts; --quiet prints none. The time limit makes the
// search last 1.2 s whatever the machine (plain BFS cannot solve blocks_medium problem 10).
TEST(CliTest, ProgressLinesOnStderrForALongPlan) {
  const std::string task = "--domain " + kData + "blocks_medium.pddl --problem " + kData +
                           "blocks_medium/problem10.pddl --engine bfs --noground_observation";
  CliRun run =
      Symbolizer("plan " + task + " --format json --progress_interval 0.25 --time_limit 1.2");
  ASSERT_EQ(run.exit_code, 1) << run.err;
  nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << run.out;
  EXPECT_EQ(j.value("outcome", ""), "TIME_LIMIT");
  const std::vector<std::string> lines = ProgressLines(run.err);
  // Events come every 0.25 s; lines at >= 0.25, 0.5, 0.75, 1.0 s of search, then the last.
  EXPECT_GE(lines.size(), 3u) << run.err;
  ASSERT_FALSE(lines.empty()) << run.err;
  EXPECT_THAT(lines.back(),
              HasSubstr("expanded " + std::to_string(j["stats"].value("expanded", 0)) + ","));
  EXPECT_THAT(lines.back(), HasSubstr("best goal count "));
  EXPECT_EQ(run.err.find('\r'), std::string::npos) << "no terminal rewriting on a pipe";

  CliRun quiet = Symbolizer("plan " + task + " --quiet --progress_interval 0.25 --time_limit 0.6");
  EXPECT_EQ(quiet.exit_code, 1) << quiet.err;
  EXPECT_TRUE(ProgressLines(quiet.err).empty()) << quiet.err;
  // A plan much shorter than the interval prints nothing by default.
  CliRun quick = Symbolizer("plan " + Blocks("problem1.pddl") + " --progress_interval 30");
  ASSERT_EQ(quick.exit_code, 0) << quick.err;
  EXPECT_TRUE(ProgressLines(quick.err).empty()) << quick.err;
}

struct DecodedGif {
  int frames = 0;
  int width = 0;
  int height = 0;
  std::vector<int> delays_cs;
  int error = 0;
};

DecodedGif DecodeGifFile(const std::string& path) {
  DecodedGif d;
  GifFileType* gif = DGifOpenFileName(path.c_str(), &d.error);
  if (gif == nullptr) return d;
  if (DGifSlurp(gif) == GIF_OK) {
    d.frames = gif->ImageCount;
    d.width = gif->SWidth;
    d.height = gif->SHeight;
    for (int i = 0; i < gif->ImageCount; ++i) {
      GraphicsControlBlock gcb;
      d.delays_cs.push_back(DGifSavedExtensionToGCB(gif, i, &gcb) == GIF_OK ? gcb.DelayTime : -1);
    }
  } else {
    d.error = gif->Error;
  }
  DGifCloseFile(gif, nullptr);
  return d;
}

TEST(CliTest, PictureStripAndGifOfASpriteBlocksPlan) {
  const std::string strip = TempPath("plan_strip.png");
  const std::string gif = TempPath("plan.gif");
  std::remove(strip.c_str());
  std::remove(gif.c_str());
  // Dashed spellings work too; --strip_gap 0 makes the strip exactly frames x frame width.
  CliRun run = Symbolizer("plan --world sprite-blocks --problem " + kData +
                          "blocks/problem1.pddl --format json --picture-strip " + strip +
                          " --gif " + gif + " --gif-delay-ms 300 --strip_gap 0 --frame_width 120");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << run.out;
  const int frames = j.value("plan_length", 0) + 1;
  ASSERT_GT(frames, 2);
  EXPECT_THAT(run.err, HasSubstr("wrote " + strip + " (" + std::to_string(frames) + " frames)"));

  absl::StatusOr<cv::Mat> picture = image::DecodeImage(ReadTestFile(strip));
  ASSERT_TRUE(picture.ok()) << picture.status();
  EXPECT_EQ(picture->cols, frames * 120);
  EXPECT_EQ(picture->rows, 120);  // sprite-blocks frames are square
  // The first and last frames differ: the plan moved blocks.
  const cv::Mat first = (*picture)(cv::Rect(0, 0, 120, 120));
  const cv::Mat last = (*picture)(cv::Rect((frames - 1) * 120, 0, 120, 120));
  EXPECT_GT(cv::norm(first, last, cv::NORM_L1), 0);

  const DecodedGif decoded = DecodeGifFile(gif);
  ASSERT_EQ(decoded.error, 0) << GifErrorString(decoded.error);
  EXPECT_EQ(decoded.frames, frames);
  EXPECT_EQ(decoded.width, 120);
  EXPECT_EQ(decoded.height, 120);
  for (int delay : decoded.delays_cs) EXPECT_EQ(delay, 30);

  // Wrapped into rows of 2 with the default gap.
  CliRun rows = Symbolizer("plan --world sprite-blocks --problem " + kData +
                           "blocks/problem1.pddl --quiet --picture_strip " + strip +
                           " --strip_columns 2 --frame_width 120");
  ASSERT_EQ(rows.exit_code, 0) << rows.err;
  picture = image::DecodeImage(ReadTestFile(strip));
  ASSERT_TRUE(picture.ok()) << picture.status();
  const int row_count = (frames + 1) / 2;
  EXPECT_EQ(picture->cols, 2 * 120 + 3 * 8);
  EXPECT_EQ(picture->rows, row_count * 120 + (row_count + 1) * 8);
}

// With --planner the pictures come from the simulator named by --sim, or a local one.
TEST(CliTest, PicturesThroughAPlannerAddress) {
  absl::StatusOr<std::unique_ptr<server::EmbeddedServices>> services =
      server::EmbeddedServices::Start(server::EmbeddedOptions());
  ASSERT_TRUE(services.ok()) << services.status();
  const std::string task =
      "plan --world sprite-blocks --problem " + kData +
      "blocks/problem1.pddl --format json --quiet --frame_width 64 --planner " +
      (*services)->planner_address();
  for (const std::string& sim : {" --sim " + (*services)->simulator_address(), std::string()}) {
    const std::string gif = TempPath("remote.gif");
    std::remove(gif.c_str());
    CliRun run = Symbolizer(task + sim + " --gif " + gif);
    ASSERT_EQ(run.exit_code, 0) << sim << ": " << run.err;
    nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << run.out;
    const DecodedGif decoded = DecodeGifFile(gif);
    ASSERT_EQ(decoded.error, 0) << sim << ": " << GifErrorString(decoded.error);
    EXPECT_EQ(decoded.frames, j.value("plan_length", 0) + 1) << sim;
    EXPECT_EQ(decoded.width, 64) << sim;
  }
}

TEST(CliTest, PictureErrorsExitTwo) {
  // Bad file names are found before planning.
  CliRun strip = Symbolizer("plan " + Blocks("problem1.pddl") + " --picture_strip out.bmp");
  EXPECT_EQ(strip.exit_code, 2);
  EXPECT_THAT(strip.err, HasSubstr("--picture_strip"));
  EXPECT_TRUE(strip.out.empty());
  CliRun gif = Symbolizer("plan " + Blocks("problem1.pddl") + " --gif out.png");
  EXPECT_EQ(gif.exit_code, 2);
  EXPECT_THAT(gif.err, HasSubstr(".gif"));
  // The text-only pddl world has no images to draw.
  CliRun text = Symbolizer("plan " + Blocks("problem1.pddl") + " --gif " + TempPath("text.gif"));
  EXPECT_EQ(text.exit_code, 2);
  EXPECT_THAT(text.err, HasSubstr("renders text"));
}

}  // namespace
}  // namespace symbolizer
