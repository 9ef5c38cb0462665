// The `symbolizer-eval` binary end to end: prodg JSON keys, planning on a small suite with a
// report folder, and exit code 2 for bad input. Runs the real executable in a child process.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/eval/suites.h"
#include "core/util/file_io.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/testing/fake_vlm_server.h"

namespace symbolizer::eval {
namespace {

namespace fs = std::filesystem;

struct ExecResult {
  int code = -1;
  std::string out;
};

ExecResult Exec(const std::string& args) {
  const std::string cmd =
      absl::StrCat(SYMBOLIZER_BINARY_DIR, "/client/symbolizer-eval ", args, " 2>/dev/null");
  ExecResult run;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) run.out.append(buf.data(), n);
  const int status = pclose(pipe);
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

const std::string kData = std::string(SYMBOLIZER_SHARED_DIR) + "/data";

TEST(EvalCommandTest, ProdgJsonHasTheIssueKeys) {
  const fs::path dir =
      fs::temp_directory_path() /
      absl::StrCat("eval_command_test_", ::testing::UnitTest::GetInstance()->random_seed());
  fs::create_directories(dir);
  const std::string truth = kData + "/prodg/hanoi/problems/problem2.pddl";
  ASSERT_TRUE(WriteFile((dir / "pairs.tsv").string(), absl::StrCat(truth, "\t", truth, "\n")).ok());
  ExecResult run = Exec(absl::StrCat("prodg --domain ", kData, "/prodg/hanoi/domain.pddl --pairs ",
                                     (dir / "pairs.tsv").string(), " --format json"));
  ASSERT_EQ(run.code, 0) << run.out;
  nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << run.out;
  for (const char* key :
       {"objects_f1_micro", "init_f1_micro", "goal_f1_micro", "objects_f1_macro", "init_f1_macro",
        "goal_f1_macro", "parsed", "plan_found", "plan_valid_on_truth"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_DOUBLE_EQ(j[key].get<double>(), 1.0) << key;
  }
  EXPECT_EQ(j["pairs"].get<int>(), 1);
  EXPECT_EQ(j["protocol"], "strict");
  // The truth against itself under ViLaIn's rules too.
  ExecResult vilain =
      Exec(absl::StrCat("prodg --domain ", kData, "/prodg/hanoi/domain.pddl --pairs ",
                        (dir / "pairs.tsv").string(), " --protocol vilain --format json"));
  ASSERT_EQ(vilain.code, 0) << vilain.out;
  j = nlohmann::json::parse(vilain.out, nullptr, false);
  EXPECT_EQ(j["protocol"], "vilain");
  EXPECT_DOUBLE_EQ(j["init_f1_micro"].get<double>(), 1.0);
  EXPECT_EQ(j["counts"]["init"]["tp"].get<int>(), 25);    // hanoi problem 2: 25 init atoms
  EXPECT_EQ(j["counts"]["objects"]["tp"].get<int>(), 7);  // 3 pegs, 4 disks

  // Planning with --suite/--out aliases: a report folder with the tables.
  ExecResult planning =
      Exec(absl::StrCat("planning --suite viplan-household --instances 2 --grounding oracle --out ",
                        (dir / "out").string(), " --data ", kData));
  EXPECT_EQ(planning.code, 0) << planning.out;
  EXPECT_THAT(planning.out, ::testing::HasSubstr("| viplan-household | 2 | 1.00 (2/2) |"));
  EXPECT_TRUE(fs::exists(dir / "out" / "report.md"));
  EXPECT_TRUE(fs::exists(dir / "out" / "results.json"));
  // Every paper-shaped table shows the paper's figures beside ours, hosted-VLM cells marked.
  EXPECT_THAT(planning.out, ::testing::HasSubstr("| ProDG Blocks | not run | not run | "
                                                 "n/r (hosted VLM) / 90.0 |"));
  EXPECT_THAT(planning.out, ::testing::HasSubstr("| Household Simple | 1.00 (2/2) | "
                                                 "n/r (hosted VLM) / 0.92 | n/r (hosted VLM) / "
                                                 "0.08 (0.92) |"));
  EXPECT_THAT(planning.out, ::testing::HasSubstr("| Kitchen | not run | not run | not run | "
                                                 "n/r (hosted VLM) / 0.60 |"));
  fs::remove_all(dir);
}

TEST(EvalCommandTest, GroundingPrintsPerDomainF1AsJsonAndWritesTheReport) {
  const fs::path dir =
      fs::temp_directory_path() /
      absl::StrCat("eval_grounding_cmd_", ::testing::UnitTest::GetInstance()->random_seed());
  fs::create_directories(dir);
  ExecResult run =
      Exec(absl::StrCat("grounding --data ", kData,
                        "/prodg --grounding oracle --format json --out ", (dir / "out").string()));
  ASSERT_EQ(run.code, 0) << run.out;
  nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << run.out;
  ASSERT_EQ(j["domains"].size(), 4u);  // three domains and "all"
  for (const auto& d : j["domains"]) {
    for (const char* variant : {"strict", "lenient"}) {
      for (const char* part : {"objects", "atoms", "goal"}) {
        EXPECT_DOUBLE_EQ(d[variant][part]["f1"].get<double>(), 1.0)
            << d["domain"] << variant << part;
      }
    }
  }
  EXPECT_EQ(j["instances"].size(), 21u);
  absl::StatusOr<std::string> md = ReadFile((dir / "out" / "report.md").string());
  ASSERT_TRUE(md.ok());
  EXPECT_THAT(*md, ::testing::HasSubstr("| all | 21 | 1.000 | 1.000 | 1.000 |"));
  // Tables 1-3 in the paper's shape, the paper's figures beside ours.
  EXPECT_THAT(*md, ::testing::HasSubstr("| ProDG Hanoi | 1.000 | 1.000 | `eval prodg --outputs` / "
                                        "0.890 | `eval prodg --outputs` / 0.890 | n/r (hosted VLM) "
                                        "/ 0.897 |"));
  EXPECT_TRUE(fs::exists(dir / "out" / "results.json"));

  // Noise on the atoms only, markdown by default.
  ExecResult noisy =
      Exec(absl::StrCat("grounding --data ", kData,
                        "/prodg --domains hanoi --grounding noisy --noise_drop 0.5 --seed 2"));
  EXPECT_EQ(noisy.code, 0);
  EXPECT_THAT(noisy.out, ::testing::HasSubstr("| hanoi | 7 | 1.000 | 0."));
  fs::remove_all(dir);
}

TEST(EvalCommandTest, VlmPlanBaselineThroughTheCommand) {
  // The model answers an empty plan: a failure per instance (exit 1), not an error.
  symbolizer::testing::FakeVlmServer server([](const symbolizer::testing::ReceivedRequest& r) {
    if (r.path != "/v1/chat/completions") return symbolizer::testing::FakeResponse{404, {}, "{}"};
    nlohmann::json reply = {
        {"choices", nlohmann::json::array(
                        {{{"message", {{"role", "assistant"}, {"content", R"({"plan": []})"}}},
                          {"finish_reason", "stop"}}})}};
    return symbolizer::testing::FakeResponse{200, {}, reply.dump()};
  });
  const std::string key = absl::StrCat(::testing::TempDir(), "/eval_cmd_key_", getpid());
  std::ofstream(key) << "sk";
  ExecResult run = Exec(absl::StrCat(
      "planning --suite viplan-blocks --instances 2 --baseline symbolizer,vlm-plan --provider "
      "openai "
      "--base-url ",
      server.url(), "/v1 --model m --api-key-file ", key, " --format json --data ", kData));
  EXPECT_EQ(run.code, 1) << run.out;
  nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << run.out;
  ASSERT_EQ(j["results"].size(), 4u);
  int vlm_plan = 0;
  for (const auto& r : j["results"]) {
    if (r["method"] == "vlm-plan") {
      ++vlm_plan;
      EXPECT_FALSE(r["success"].get<bool>());
      EXPECT_EQ(r["error"], "");
      EXPECT_EQ(r["vlm_calls"], 1);
    } else {
      EXPECT_TRUE(r["success"].get<bool>());
    }
  }
  EXPECT_EQ(vlm_plan, 2);
  EXPECT_EQ(server.request_count(), 2);
}

// Every suite takes its problems from --data: a scratch folder in ViPlan's layout with a split
// that is not shipped ("medium", "hard") runs exactly those problems, not the built-in ones.
TEST(EvalCommandTest, ViplanSuitesRunTheProblemsOfTheDataFolder) {
  const fs::path dir =
      fs::temp_directory_path() /
      absl::StrCat("eval_suite_data_", ::testing::UnitTest::GetInstance()->random_seed());
  const fs::path blocks = dir / "viplan" / "blocksworld", household = dir / "viplan" / "household";
  fs::create_directories(blocks / "problems" / "medium");
  fs::create_directories(household / "hard");
  const fs::path shipped = fs::path(kData) / "viplan";
  fs::copy_file(shipped / "blocksworld" / "domain.pddl", blocks / "domain.pddl");
  fs::copy_file(shipped / "blocksworld" / "problems" / "simple" / "simple_problem_3.pddl",
                blocks / "problems" / "medium" / "scratch_a.pddl");
  fs::copy_file(shipped / "blocksworld" / "problems" / "simple" / "simple_problem_7.pddl",
                blocks / "problems" / "medium" / "scratch_b.pddl");
  fs::copy_file(shipped / "household" / "domain.pddl", household / "domain.pddl");
  fs::copy_file(shipped / "household" / "simple" / "sorting_books_simple.pddl",
                household / "hard" / "scratch_books.pddl");

  ExecResult run = Exec(absl::StrCat("planning --suite viplan-blocks,viplan-household ",
                                     "--grounding oracle --format json --data ", dir.string(),
                                     " --out ", (dir / "out").string()));
  EXPECT_EQ(run.code, 0) << run.out;
  nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << run.out;
  std::vector<std::string> names, groups;
  for (const auto& row : j["results"]) {
    names.push_back(row["name"].get<std::string>());
    groups.push_back(row["group"].get<std::string>());
    EXPECT_TRUE(row["success"].get<bool>()) << row.dump();
  }
  EXPECT_THAT(names,
              ::testing::ElementsAre("medium/scratch_a", "medium/scratch_b", "hard/scratch_books"));
  EXPECT_THAT(groups,
              ::testing::ElementsAre("ViPlan Blocksworld (medium)", "ViPlan Blocksworld (medium)",
                                     "ViPlan Household (hard)"));
  // Table 6 reports them by split.
  const std::string report = ReadFile((dir / "out" / "report.md").string()).value_or("");
  EXPECT_THAT(report, ::testing::HasSubstr("| Blocksworld Simple | not run |"));
  EXPECT_THAT(report, ::testing::HasSubstr("| Blocksworld Medium | 1.00 (2/2) |"));
  EXPECT_THAT(report, ::testing::HasSubstr("| Blocksworld Hard | not run |"));
  EXPECT_THAT(report, ::testing::HasSubstr("| Household Hard | 1.00 (1/1) |"));

  // Without data for a suite, its world's built-in examples run (ViPlan's simple split).
  ExecResult builtin =
      Exec(absl::StrCat("planning --suite viplan-household --instances 1 ",
                        "--grounding oracle --format json --data ", (dir / "nothing").string()));
  EXPECT_EQ(builtin.code, 0) << builtin.out;
  EXPECT_THAT(builtin.out, ::testing::HasSubstr("\"ViPlan Household (simple)\""));
  fs::remove_all(dir);
}

// Per-file counts {tp, fp, fn} of objects, init and goal.
struct Counts {
  int64_t tp, fp, fn;
};
void ExpectCounts(const nlohmann::json& counts, const Counts& want, const std::string& what) {
  EXPECT_EQ(counts["tp"].get<int64_t>(), want.tp) << what;
  EXPECT_EQ(counts["fp"].get<int64_t>(), want.fp) << what;
  EXPECT_EQ(counts["fn"].get<int64_t>(), want.fn) << what;
}

// tests/data/prodg_malformed: generated problems 1-6 of ProDG blocksworld problem 1 (5 objects,
// 9 init atoms, 3 goal atoms), each malformed in its own way (see the README there). Both
// protocols through the binary, with the counts worked out by hand from the rules in
// docs/eval.md.
TEST(EvalCommandTest, ProdgProtocolsScoreTheMalformedFixturesAsDocumented) {
  const std::string fixtures = std::string(SYMBOLIZER_SOURCE_DIR) + "/tests/data/prodg_malformed";
  struct Expected {
    const char* why;
    bool parsed;
    Counts strict[3], vilain[3];
  };
  const Expected expected[] = {
      // The define closed after :init: strict reads no s-expression; vilain every section.
      {"init closed early, goal outside the define",
       false,
       {{0, 0, 5}, {0, 0, 9}, {0, 0, 3}},
       {{5, 0, 0}, {9, 0, 0}, {3, 0, 0}}},
      // (:goal (and (on ...)) (on ...) (on ...)): strict keeps the :goal's three literals; vilain
      // stops at the ")" closing the (and ...).
      {"goal conjunction closed early",
       false,
       {{5, 0, 0}, {9, 0, 0}, {3, 0, 0}},
       {{5, 0, 0}, {9, 0, 0}, {1, 0, 2}}},
      {"no :objects", false, {{0, 0, 5}, {9, 0, 0}, {3, 0, 0}}, {{0, 0, 5}, {9, 0, 0}, {3, 0, 0}}},
      // Prose around the problem and a stray ")": strict reads nothing; vilain reads the
      // comment in :init as words of the next atom, which then misses.
      {"stray text, comment, extra )",
       false,
       {{0, 0, 5}, {0, 0, 9}, {0, 0, 3}},
       {{5, 0, 0}, {8, 1, 1}, {3, 0, 0}}},
      // (:OBJECTS / (:INIT: strict folds case; vilain's markers are lower case. The repeated init
      // atom counts once (strict) or is not read (vilain); the negative literal is an extra item.
      {"upper-case sections, repeated atom, negative goal",
       true,
       {{5, 0, 0}, {9, 0, 0}, {3, 1, 0}},
       {{0, 0, 5}, {0, 0, 9}, {3, 1, 0}}},
      // Untyped objects differ from typed truth items under both protocols.
      {"untyped objects, repeated goal atom",
       false,
       {{0, 5, 5}, {9, 0, 0}, {3, 0, 0}},
       {{0, 5, 5}, {9, 0, 0}, {3, 0, 0}}},
  };
  const char* const parts[] = {"objects", "init", "goal"};
  for (const char* protocol : {"strict", "vilain"}) {
    SCOPED_TRACE(protocol);
    ExecResult run = Exec(absl::StrCat("prodg --outputs ", fixtures, " --data ", kData,
                                       " --protocol ", protocol, " --format json"));
    ASSERT_EQ(run.code, 0) << run.out;
    nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << run.out;
    EXPECT_EQ(j["protocol"], protocol);
    ASSERT_EQ(j["groups"].size(), 1u);
    const nlohmann::json& g = j["groups"][0];
    EXPECT_EQ(g["domain"], "blocksworld");
    EXPECT_EQ(g["step"], "fixtures");
    EXPECT_EQ(g["other_protocol"]["protocol"],
              std::string(protocol) == "strict" ? "vilain" : "strict");
    ASSERT_EQ(g["details"].size(), 6u);
    const bool vilain = std::string(protocol) == "vilain";
    for (size_t k = 0; k < 6; ++k) {
      const Expected& e = expected[k];
      const nlohmann::json& d = g["details"][k];
      EXPECT_THAT(d["generated"].get<std::string>(),
                  ::testing::EndsWith(absl::StrCat("/problem", k + 1, ".pddl")));
      EXPECT_EQ(d["parsed"].get<bool>(), e.parsed) << e.why;
      for (int p = 0; p < 3; ++p) {
        ExpectCounts(d[parts[p]], vilain ? e.vilain[p] : e.strict[p],
                     absl::StrCat(e.why, ": ", parts[p]));
      }
    }
    // The repeated goal atom of problem 6 is matched twice under vilain (precision 4/4).
    EXPECT_EQ(g["details"][5]["goal"]["tp_predicted"].get<int>(), vilain ? 4 : 3);
  }

  // Text: both protocols side by side, then the paper-shaped tables.
  ExecResult text = Exec(absl::StrCat("prodg --outputs ", fixtures, " --data ", kData));
  ASSERT_EQ(text.code, 0);
  // objects micro F1: strict tp 10 fp 5 fn 20 (20/45), vilain tp 15 fp 5 fn 15 (30/50).
  EXPECT_THAT(text.out,
              ::testing::HasSubstr("| blocksworld | fixtures | 6 | 0.167 | 0.444 | 0.600 | "
                                   "not in the paper | "));
  EXPECT_THAT(text.out, ::testing::HasSubstr("## Table 1 shape"));
  EXPECT_THAT(text.out,
              ::testing::HasSubstr(
                  "| ProDG Blocks | `eval prodg --outputs` / 0.970 | `eval prodg --outputs` "
                  "/ 0.980 | n/r (hosted VLM) / 0.929 |"));
}

// ViLaIn's published GPT-4 outputs (problems 1-7, 70 files per domain and step): under
// --protocol vilain the pooled counts are those of ViLaIn's section rules, worked out for every
// file by a separate script (not this code) applying evaluate.py's rules as docs/eval.md states
// them; under strict, the files that are not one s-expression score nothing.
TEST(EvalCommandTest, ProdgVilainProtocolOnViLaInsPublishedOutputs) {
  struct Group {
    const char* domain;
    const char* step;
    Counts objects, init, goal;  // vilain, pooled over the 70 files
    int unreadable;              // files the strict reading rejects
  };
  const Group groups[] = {
      {"blocksworld", "plain", {400, 20, 10}, {462, 115, 148}, {227, 11, 33}, 1},
      {"blocksworld", "refine_once", {405, 20, 5}, {491, 189, 119}, {234, 8, 26}, 0},
      {"blocksworld", "refine_twice", {406, 20, 4}, {492, 205, 118}, {232, 12, 28}, 2},
      {"cooking", "plain", {540, 20, 0}, {399, 91, 241}, {232, 6, 8}, 0},
      {"cooking", "refine_once", {540, 20, 0}, {637, 7, 3}, {240, 0, 0}, 0},
      {"cooking", "refine_twice", {540, 20, 0}, {640, 3, 0}, {240, 0, 0}, 0},
      {"hanoi", "plain", {540, 70, 20}, {1089, 667, 1481}, {10, 340, 340}, 1},
      {"hanoi", "refine_once", {539, 70, 21}, {1337, 719, 1233}, {159, 237, 191}, 2},
      {"hanoi", "refine_twice", {538, 68, 22}, {1324, 855, 1246}, {156, 239, 194}, 2},
  };
  ExecResult run = Exec(absl::StrCat("prodg --outputs ", kData, "/vilain_gpt4_outputs --data ",
                                     kData, " --protocol vilain --format json"));
  ASSERT_EQ(run.code, 0) << run.out;
  nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << run.out;
  ASSERT_EQ(j["groups"].size(), 9u);
  for (size_t i = 0; i < 9; ++i) {
    const Group& want = groups[i];
    const nlohmann::json& g = j["groups"][i];
    const std::string name = absl::StrCat(want.domain, "/", want.step);
    ASSERT_EQ(g["domain"], want.domain);
    ASSERT_EQ(g["step"], want.step);
    EXPECT_EQ(g["pairs"].get<int>(), 70) << name;
    ExpectCounts(g["counts"]["objects"], want.objects, name + " objects");
    ExpectCounts(g["counts"]["init"], want.init, name + " init");
    ExpectCounts(g["counts"]["goal"], want.goal, name + " goal");
    const Counts& o = want.objects;
    EXPECT_DOUBLE_EQ(g["objects_f1_micro"].get<double>(),
                     2.0 * o.tp / static_cast<double>(2 * o.tp + o.fp + o.fn))
        << name;
  }

  // Strict: the files that are not one s-expression score nothing; every other file scores as
  // under vilain (on these outputs the two readings differ only there).
  ExecResult strict_run = Exec(absl::StrCat(
      "prodg --outputs ", kData, "/vilain_gpt4_outputs --data ", kData, " --format json"));
  ASSERT_EQ(strict_run.code, 0);
  nlohmann::json strict = nlohmann::json::parse(strict_run.out, nullptr, false);
  ASSERT_FALSE(strict.is_discarded());
  EXPECT_EQ(strict["protocol"], "strict");
  for (size_t i = 0; i < 9; ++i) {
    const nlohmann::json& s = strict["groups"][i];
    const nlohmann::json& v = j["groups"][i];
    const std::string name = absl::StrCat(groups[i].domain, "/", groups[i].step);
    EXPECT_EQ(s["objects_f1_micro"], v["other_protocol"]["objects_f1_micro"]) << name;
    int unreadable = 0;
    for (size_t k = 0; k < 70; ++k) {
      const nlohmann::json& sd = s["details"][k];
      const nlohmann::json& vd = v["details"][k];
      EXPECT_TRUE(vd["readable"].get<bool>());
      for (const char* part : {"objects", "init", "goal"}) {
        if (sd["readable"].get<bool>()) {
          EXPECT_EQ(sd[part]["tp"], vd[part]["tp"]) << name << " " << k << part;
          EXPECT_EQ(sd[part]["fp"], vd[part]["fp"]) << name << " " << k << part;
        } else {
          EXPECT_EQ(sd[part]["tp"].get<int>() + sd[part]["fp"].get<int>(), 0) << name << " " << k;
        }
      }
      unreadable += !sd["readable"].get<bool>();
    }
    EXPECT_EQ(unreadable, groups[i].unreadable) << name;
    if (unreadable > 0) {
      EXPECT_LT(s["objects_f1_micro"].get<double>(), v["objects_f1_micro"].get<double>()) << name;
    }
  }
}

// The usage lists the suite registry: every suite with its doc, in report order.
TEST(EvalCommandTest, HelpListsEverySuiteOfTheRegistryInReportOrder) {
  const ExecResult help = Exec("--help");
  EXPECT_EQ(help.code, 0);
  size_t last = 0;
  for (const std::string& name : SuiteNames()) {
    const SuiteEntry* suite = SuiteRegistry().Find(name);
    ASSERT_NE(suite, nullptr) << name;
    const size_t at = help.out.find(absl::StrCat("  ", name, " "));
    ASSERT_NE(at, std::string::npos) << name << " missing from:\n" << help.out;
    EXPECT_GT(at, last) << name << " out of report order";
    EXPECT_NE(help.out.find(suite->doc, at), std::string::npos) << suite->doc;
    last = at;
  }
  EXPECT_EQ(SuiteNames().front(), "prodg");
  EXPECT_EQ(SuiteNames().size(), SuiteRegistry().entries().size());
}

TEST(EvalCommandTest, BadInputExitsWithTwo) {
  EXPECT_EQ(Exec("planning --baseline nope").code, 2);
  EXPECT_EQ(Exec("planning --baseline vlm-plan --model m").code, 2);  // no base URL
  EXPECT_EQ(Exec("grounding --data /nonexistent").code, 2);
  EXPECT_EQ(Exec(absl::StrCat("grounding --data ", kData, "/prodg --grounding vlm")).code, 2);
  EXPECT_EQ(Exec("prodg --pairs /nonexistent.tsv").code, 2);  // no --domain
  EXPECT_EQ(Exec(absl::StrCat("prodg --domain ", kData,
                              "/prodg/hanoi/domain.pddl --pairs /nonexistent.tsv"))
                .code,
            2);
  EXPECT_EQ(Exec("planning --suite nope").code, 2);
  EXPECT_EQ(Exec("planning --noise-rates 0,2").code, 2);
  EXPECT_EQ(Exec("frobnicate").code, 2);
  EXPECT_EQ(
      Exec(absl::StrCat("prodg --outputs ", kData, "/vilain_gpt4_outputs --protocol lenient")).code,
      2);
  EXPECT_EQ(Exec("prodg --outputs /nonexistent").code, 2);
  EXPECT_EQ(Exec(absl::StrCat("prodg --outputs ", kData, "/prodg")).code,
            2);  // not ViLaIn's layout
}

}  // namespace
// `eval execution`: open and closed loop side by side on the same instances. Without disturbance
// and noise both succeed everywhere; the table's counts agree with results.json.
TEST(EvalCommandTest, ExecutionComparesOpenAndClosedLoop) {
  const fs::path dir =
      fs::temp_directory_path() /
      absl::StrCat("eval_execution_", ::testing::UnitTest::GetInstance()->random_seed());
  fs::create_directories(dir);
  ExecResult run = Exec(absl::StrCat("execution --suite prodg --instances 1 ",
                                     "--disturbances 0,0.3 --noise-rates 0,0.05 --seed 4 --out ",
                                     (dir / "out").string(), " --data ", kData));
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_THAT(run.out,
              ::testing::HasSubstr(
                  "| suite | disturbance | noise | instances | open success | closed success "
                  "| open actions | closed actions | closed looks | closed replans | replan ms | "
                  "first plan ms | errors |"));
  EXPECT_THAT(run.out, ::testing::HasSubstr("| prodg | 0.00 | 0.00 | 3 | 1.00 (3/3) | "
                                            "1.00 (3/3) |"));
  const std::string report = ReadFile((dir / "out" / "report.md").string()).value_or("");
  EXPECT_THAT(report, ::testing::HasSubstr("| prodg | 0.30 | 0.05 | 3 |"));
  EXPECT_TRUE(fs::exists(dir / "out" / "success_vs_disturbance.png"));
  EXPECT_TRUE(fs::exists(dir / "out" / "success_vs_noise.png"));

  nlohmann::json j = nlohmann::json::parse(
      ReadFile((dir / "out" / "results.json").string()).value_or(""), nullptr, false);
  ASSERT_FALSE(j.is_discarded());
  ASSERT_EQ(j["results"].size(),
            3u * 2 * 2 * 2);  // 3 domains x 1 instance x disturbances x noise x loops
  int disturbed_replans = 0;
  for (const auto& r : j["results"]) {
    EXPECT_EQ(r["error"], "") << r.dump();
    const bool closed = r["loop"] == "closed";
    if (!closed) {
      EXPECT_EQ(r["replans"], 0) << r.dump();
    }
    if (r["disturbance"] == 0.0 && r["noise"] == 0.0) {
      EXPECT_TRUE(r["success"].get<bool>()) << r.dump();
      EXPECT_EQ(r["replans"], 0) << r.dump();
    }
    // With exact grounding, a goal the session saw is a goal the true world holds.
    if (closed && r["noise"] == 0.0 && r["status"] == "SESSION_STATUS_GOAL_REACHED") {
      EXPECT_TRUE(r["success"].get<bool>()) << r.dump();
    }
    // Every action executed in closed loop is looked at, at least once.
    if (closed) {
      EXPECT_GE(r["looks"].get<int>(), r["actions_executed"].get<int>()) << r.dump();
    }
    if (closed && r["disturbance"] == 0.3) disturbed_replans += r["replans"].get<int>();
  }
  EXPECT_GT(disturbed_replans, 0);  // the disturbances were felt, and answered by replanning

  ExecResult bad = Exec("execution --suite prodg --disturbances 2");
  EXPECT_EQ(bad.code, 2);
  fs::remove_all(dir);
}

}  // namespace symbolizer::eval
