// eval prodg scoring on the real ProDG files and on hand-made perturbations whose expected
// scores are computed by hand below.
#include "client/eval/prodg_score.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/eval/paper_tables.h"
#include "core/util/file_io.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/simulator.h"

namespace symbolizer::eval {
namespace {

namespace fs = std::filesystem;

const std::string kProdg = std::string(SYMBOLIZER_SHARED_DIR) + "/data/prodg";

class ProdgScoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sim::RegisterBuiltinWorlds(registry_);
    simulator_ = std::make_unique<sim::Simulator>(registry_);
    dir_ = fs::temp_directory_path() /
           absl::StrCat("prodg_score_test_", ::testing::UnitTest::GetInstance()->random_seed(), "_",
                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    EXPECT_TRUE(WriteFile(path, text).ok());
    return path;
  }
  std::string Domain(const std::string& domain) {
    absl::StatusOr<std::string> text = ReadFile(kProdg + "/" + domain + "/domain.pddl");
    EXPECT_TRUE(text.ok()) << text.status();
    return text.value_or("");
  }

  sim::WorldRegistry registry_;
  std::unique_ptr<sim::Simulator> simulator_;
  fs::path dir_;
};

TEST_F(ProdgScoreTest, TruthAgainstItselfScoresOneOnEveryDomain) {
  for (const std::string domain : {"blocksworld", "cooking", "hanoi"}) {
    std::vector<ProdgPair> pairs;
    for (int i = 1; i <= 7; ++i) {
      const std::string p = absl::StrCat(kProdg, "/", domain, "/problems/problem", i, ".pddl");
      pairs.push_back({p, p});
    }
    absl::StatusOr<ProdgScore> score = ScoreProdg(Domain(domain), pairs, {}, *simulator_);
    ASSERT_TRUE(score.ok()) << score.status();
    const nlohmann::json j = ProdgScoreJson(*score);
    for (const char* key :
         {"objects_f1_micro", "init_f1_micro", "goal_f1_micro", "objects_f1_macro", "init_f1_macro",
          "goal_f1_macro", "parsed", "plan_found", "plan_valid_on_truth"}) {
      EXPECT_DOUBLE_EQ(j[key].get<double>(), 1.0) << domain << " " << key << "\n"
                                                  << ProdgScoreText(*score);
    }
    EXPECT_EQ(j["pairs"].get<int>(), 7);
  }
}

// Blocksworld problem 1 (5 objects, 9 init atoms, 3 goal literals) and perturbations of it.
constexpr char kObjects[] =
    "(:objects green_block - block yellow_block - block red_block - block pink_block - block "
    "robot - robot)";
constexpr char kInit[] =
    "(ontable green_block) (ontable yellow_block) (ontable red_block) (ontable pink_block) "
    "(clear green_block) (clear yellow_block) (clear red_block) (handempty robot)";
constexpr char kGoal[] = "(on pink_block red_block) (on red_block yellow_block)";

TEST_F(ProdgScoreTest, PerturbedProblemsGiveTheHandComputedScores) {
  const std::string truth = kProdg + "/blocksworld/problems/problem1.pddl";
  // A: (clear pink_block) dropped from init, (on yellow_block green_block) dropped from the goal.
  // Pink cannot be picked up any more, so there is no plan.
  const std::string a =
      Write("a.pddl", absl::StrCat("(define (problem a) (:domain blocksworld) ", kObjects,
                                   " (:init ", kInit, ") (:goal (and ", kGoal, ")))"));
  // B: upper case and odd whitespace (normalised away), pink_block typed robot (an object error,
  // and the strict parser rejects (ontable pink_block)), one extra init atom.
  const std::string b =
      Write("b.pddl",
            "(DEFINE (PROBLEM b)\n\t(:DOMAIN blocksworld)\n(:OBJECTS Green_Block YELLOW_BLOCK "
            "red_block - "
            "block\n  Pink_Block - ROBOT  robot - robot)\n(:INIT (ONTABLE green_block) (ontable "
            "yellow_block)(ontable red_block) (ontable pink_block) (clear green_block) (clear "
            "yellow_block) (clear red_block) (clear pink_block) (handempty robot) (on green_block "
            "red_block))\n(:goal (AND (on pink_block red_block) (on red_block yellow_block)  (on "
            "yellow_block green_block))))");
  // C: the full truth plus an extra negative goal literal; solvable, and its plan also solves
  // the truth.
  const std::string c =
      Write("c.pddl", absl::StrCat("(define (problem c) (:domain blocksworld) ", kObjects,
                                   " (:init ", kInit, " (clear pink_block)) (:goal (and ", kGoal,
                                   " (on yellow_block green_block) (not (clear green_block)))))"));
  // D: not even an s-expression.
  const std::string d = Write("d.pddl", "(define (problem d) (:objects red_block - block");
  const std::vector<ProdgPair> pairs = {
      {truth, truth}, {a, truth}, {b, truth}, {c, truth}, {d, truth}};

  absl::StatusOr<ProdgScore> score = ScoreProdg(Domain("blocksworld"), pairs, {}, *simulator_);
  ASSERT_TRUE(score.ok()) << score.status();
  const nlohmann::json j = ProdgScoreJson(*score);
  SCOPED_TRACE(ProdgScoreText(*score));

  // Objects: self 5/0/0, A 5/0/0, B 4/1/1 (F1 0.8), C 5/0/0, D 0/0/5 (F1 0).
  EXPECT_DOUBLE_EQ(j["objects_f1_micro"].get<double>(), 38.0 / 45.0);  // tp 19 fp 1 fn 6
  EXPECT_DOUBLE_EQ(j["objects_f1_macro"].get<double>(), (1 + 1 + 0.8 + 1 + 0) / 5.0);
  // Init: self 9/0/0, A 8/0/1 (16/17), B 9/1/0 (18/19), C 9/0/0, D 0/0/9.
  EXPECT_DOUBLE_EQ(j["init_f1_micro"].get<double>(), 70.0 / 81.0);  // tp 35 fp 1 fn 10
  EXPECT_DOUBLE_EQ(j["init_f1_macro"].get<double>(), (1 + 16.0 / 17 + 18.0 / 19 + 1 + 0) / 5.0);
  // Goal: self 3/0/0, A 2/0/1 (0.8), B 3/0/0, C 3/1/0 (6/7), D 0/0/3.
  EXPECT_DOUBLE_EQ(j["goal_f1_micro"].get<double>(), 22.0 / 27.0);  // tp 11 fp 1 fn 4
  EXPECT_DOUBLE_EQ(j["goal_f1_macro"].get<double>(), (1 + 0.8 + 1 + 6.0 / 7 + 0) / 5.0);
  // Parsed: self, A, C. Plans: self and C (A is unsolvable); both solve the truth.
  EXPECT_DOUBLE_EQ(j["parsed"].get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(j["plan_found"].get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(j["plan_valid_on_truth"].get<double>(), 0.4);
  EXPECT_EQ(j["pairs"].get<int>(), 5);
  EXPECT_FALSE(score->pairs[2].parsed);
  EXPECT_TRUE(score->pairs[2].readable);
  EXPECT_FALSE(score->pairs[4].readable);
  EXPECT_EQ(score->pairs[1].outcome, SearchOutcome::kUnsolvable);
  EXPECT_GE(score->pairs[3].plan_length, 6);  // three stack moves of two steps each at least
}

TEST_F(ProdgScoreTest, APlanThatOnlySolvesTheGeneratedProblemIsNotValidOnTheTruth) {
  const std::string truth = kProdg + "/blocksworld/problems/problem1.pddl";
  // The goal misread as a different tower: a plan exists but leaves the true goal unmet.
  const std::string wrong =
      Write("wrong.pddl",
            absl::StrCat("(define (problem w) (:domain blocksworld) ", kObjects, " (:init ", kInit,
                         " (clear pink_block)) (:goal (and (on green_block pink_block))))"));
  absl::StatusOr<ProdgScore> score =
      ScoreProdg(Domain("blocksworld"), {{wrong, truth}}, {}, *simulator_);
  ASSERT_TRUE(score.ok()) << score.status();
  EXPECT_TRUE(score->pairs[0].plan_found);
  EXPECT_TRUE(score->pairs[0].plan_valid_on_generated);
  EXPECT_FALSE(score->pairs[0].plan_valid_on_truth);
  EXPECT_THAT(score->pairs[0].truth_failure, ::testing::HasSubstr("goal"));
  EXPECT_DOUBLE_EQ(ProdgScoreJson(*score)["plan_valid_on_truth"].get<double>(), 0.0);
}

TEST_F(ProdgScoreTest, MissingGeneratedFileCountsAsUnparsedButMissingTruthIsAnError) {
  const std::string truth = kProdg + "/blocksworld/problems/problem1.pddl";
  const std::string missing = (dir_ / "missing.pddl").string();
  absl::StatusOr<ProdgScore> score =
      ScoreProdg(Domain("blocksworld"), {{missing, truth}}, {}, *simulator_);
  ASSERT_TRUE(score.ok()) << score.status();
  EXPECT_FALSE(score->pairs[0].parsed);
  EXPECT_THAT(score->pairs[0].error, ::testing::HasSubstr("missing.pddl"));
  EXPECT_DOUBLE_EQ(score->objects.Micro(), 0.0);

  absl::StatusOr<ProdgScore> bad =
      ScoreProdg(Domain("blocksworld"), {{truth, missing}}, {}, *simulator_);
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kNotFound);
}

TEST(ParsePairsTest, ReadsTabSeparatedPathsRelativeToTheFolder) {
  absl::StatusOr<std::vector<ProdgPair>> pairs =
      ParsePairs("# comment\n\ngen/p1.pddl\ttruth/p1.pddl\r\n/abs/g.pddl\t/abs/t.pddl\n", "/base");
  ASSERT_TRUE(pairs.ok()) << pairs.status();
  ASSERT_EQ(pairs->size(), 2u);
  EXPECT_EQ((*pairs)[0].generated, "/base/gen/p1.pddl");
  EXPECT_EQ((*pairs)[0].truth, "/base/truth/p1.pddl");
  EXPECT_EQ((*pairs)[1].generated, "/abs/g.pddl");

  absl::StatusOr<std::vector<ProdgPair>> bad = ParsePairs("a.pddl b.pddl\n", "");
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(bad.status().message(), ::testing::HasSubstr("line 1"));
  EXPECT_EQ(ParsePairs("\n# nothing\n", "").status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(ExtractProblemItemsTest, NormalisesCaseTypesAndPolarity) {
  absl::StatusOr<ProblemItems> items = ExtractProblemItems(
      "(define (problem p) (:objects A B - Block C) (:init (ON a b) (on a b) (not (clear c)) "
      "(= (total-cost) 0)) (:goal (and (On B A) (not (Clear a)) (or (p) (q)))))");
  ASSERT_TRUE(items.ok()) << items.status();
  EXPECT_EQ(items->objects, (std::vector<Object>{{"a", "block"}, {"b", "block"}, {"c", "object"}}));
  EXPECT_EQ(items->init, (std::vector<Atom>{{"on", {"a", "b"}, false}}));
  EXPECT_EQ(items->goal, (std::vector<Atom>{{"clear", {"a"}, true}, {"on", {"b", "a"}, false}}));
  EXPECT_FALSE(ExtractProblemItems("(:objects a").ok());
  EXPECT_FALSE(ExtractProblemItems("(domain x)").ok());
}

// ---- The vilain protocol (issue 16): ViLaIn's section rules ----

using ::testing::ElementsAre;
using ::testing::IsEmpty;

TEST(VilainSectionsTest, ReadEachSectionByPositionWhateverTheFileStructure) {
  // :init closed one parenthesis early: the define ends there and (:goal ...) is outside it.
  SectionItems s = ExtractVilainSections(
      "(define (problem p) (:domain d)\n (:objects a b - block\n\t r - robot c)\n"
      " (:init (on a b)\n   (clear  a)))\n (:goal (and (on b a) (not (clear b)))))\n)");
  EXPECT_THAT(s.objects, ElementsAre("a - block", "b - block", "r - robot", "c"));
  EXPECT_THAT(s.init, ElementsAre("(on a b)", "(clear a)"));
  // "(not (clear b))" reads as one item, the words since the last parenthesis.
  EXPECT_THAT(s.goal, ElementsAre("(on b a)", "(not clear b)"));

  // The goal's (and ...) closed after its first atom: reading stops at the ")" closing it.
  s = ExtractVilainSections("(:init (x)) (:goal (and (on a b)) (on b c))");
  EXPECT_THAT(s.goal, ElementsAre("(on a b)"));
  // No (:objects: no objects; objects need an (:init after them, init a (:goal after it.
  s = ExtractVilainSections("(define (:init (on a b)) (:goal (on a b)))");
  EXPECT_THAT(s.objects, IsEmpty());
  EXPECT_THAT(s.init, ElementsAre("(on a b)"));
  s = ExtractVilainSections("(:goal (g)) (:objects a) (:init (on a b))");
  EXPECT_THAT(s.objects, ElementsAre("a"));
  EXPECT_THAT(s.init, IsEmpty());
  EXPECT_THAT(s.goal, ElementsAre("(g)"));
  // Case-sensitive markers: (:OBJECTS / (:INIT are not sections; words keep their case.
  s = ExtractVilainSections("(:OBJECTS a) (:INIT (On A b)) (:goal (On A b))");
  EXPECT_THAT(s.objects, IsEmpty());
  EXPECT_THAT(s.init, IsEmpty());
  EXPECT_THAT(s.goal, ElementsAre("(On A b)"));
  // Greedy spans: objects run to the last (:init, so the first :init's words become names; an
  // erased ")" or "(:init" between two spaces leaves an empty name; init reading stops at the
  // ")" closing the first :init; a comment is text.
  s = ExtractVilainSections("(:objects a ) b (:init (p a)) (:init (q)) (:goal ; c\n (p a))");
  EXPECT_THAT(s.objects, ElementsAre("a", "", "b", "", "(p", "a"));
  EXPECT_THAT(s.init, ElementsAre("(p a)"));
  EXPECT_THAT(s.goal, ElementsAre("(; c p a)"));
  // No sections at all.
  s = ExtractVilainSections("I cannot help with that.");
  EXPECT_THAT(s.objects, IsEmpty());
  EXPECT_THAT(s.init, IsEmpty());
  EXPECT_THAT(s.goal, IsEmpty());
}

TEST(VilainSectionsTest, ListMatchingCountsEveryEntryOnItsSide) {
  // Truth [a, b, c]; predicted [a, a, d]: a found (recall 1/3); a, a matched, d not (2/3).
  const MatchCounts c = MatchLists({"a", "a", "d"}, {"a", "b", "c"});
  EXPECT_EQ(c.tp, 1);
  EXPECT_EQ(c.fn, 2);
  EXPECT_EQ(c.tp_predicted, 2);
  EXPECT_EQ(c.fp, 1);
  EXPECT_DOUBLE_EQ(c.Precision(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(c.Recall(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(c.F1(), 2 * (2.0 / 3) * (1.0 / 3) / (2.0 / 3 + 1.0 / 3));
  // Without repeats it is set matching, and F1 is exactly 2TP / (2TP + FP + FN).
  const MatchCounts s = MatchLists({"a", "d", "b"}, {"a", "b", "c"});
  EXPECT_EQ(s.F1(), 4.0 / 6.0);
  EXPECT_EQ(MatchLists({}, {}).F1(), 1.0);
  EXPECT_EQ(MatchLists({"x"}, {}).F1(), 0.0);
}

// The malformed files among ViLaIn's published GPT-4 outputs (problems 1-7): each closes its goal
// with one ")" too many, so the strict reading scores nothing, while ViLaIn's rules score every
// section. Expected counts: the section rules applied by hand to each file and its truth.
TEST_F(ProdgScoreTest, MalformedVilainOutputsScoreOnlyUnderTheVilainProtocol) {
  const std::string outputs = std::string(SYMBOLIZER_SHARED_DIR) + "/data/vilain_gpt4_outputs";
  struct Case {
    const char* domain;
    const char* step;
    int k;
    MatchCounts objects, init, goal;  // vilain: tp, fp, fn
  };
  const Case cases[] = {
      {"blocksworld", "refine_twice", 27, {6, 0, 0}, {8, 2, 2}, {3, 2, 2}},
      {"blocksworld", "refine_twice", 61, {6, 1, 1}, {5, 8, 5}, {4, 1, 1}},
      {"hanoi", "refine_once", 66, {12, 1, 0}, {11, 13, 64}, {0, 10, 9}},
      {"hanoi", "refine_once", 70, {12, 1, 0}, {14, 11, 61}, {0, 10, 9}},
      {"hanoi", "refine_twice", 66, {12, 1, 0}, {12, 10, 63}, {0, 9, 9}},
      {"hanoi", "refine_twice", 70, {12, 0, 0}, {15, 8, 60}, {0, 9, 9}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(absl::StrCat(c.domain, "/", c.step, "/problem", c.k));
    const ProdgPair pair{
        absl::StrCat(outputs, "/", c.domain, "/", c.step, "/problems/problem", c.k, ".pddl"),
        absl::StrCat(kProdg, "/", c.domain, "/problems/problem", (c.k - 1) / 10 + 1, ".pddl")};
    ProdgOptions options;
    options.plan = false;
    absl::StatusOr<ProdgScore> strict = ScoreProdg(Domain(c.domain), {pair}, options, *simulator_);
    options.protocol = ProdgProtocol::kVilain;
    absl::StatusOr<ProdgScore> vilain = ScoreProdg(Domain(c.domain), {pair}, options, *simulator_);
    ASSERT_TRUE(strict.ok() && vilain.ok());
    const PairScore& s = strict->pairs[0];
    const PairScore& v = vilain->pairs[0];
    EXPECT_FALSE(s.readable);
    EXPECT_FALSE(s.parsed);
    EXPECT_FALSE(v.parsed);  // `parsed` is the strict parser's verdict under both protocols
    EXPECT_TRUE(v.readable);
    EXPECT_EQ(s.objects.tp + s.init.tp + s.goal.tp + s.objects.fp + s.init.fp + s.goal.fp, 0);
    EXPECT_EQ(s.objects.fn, c.objects.tp + c.objects.fn);  // every truth item missed
    for (const auto& [got, want] :
         {std::pair{v.objects, c.objects}, std::pair{v.init, c.init}, std::pair{v.goal, c.goal}}) {
      EXPECT_EQ(got.tp, want.tp);
      EXPECT_EQ(got.fp, want.fp);
      EXPECT_EQ(got.fn, want.fn);
      EXPECT_EQ(got.tp_predicted, want.tp);  // these files repeat no item
    }
  }
}

TEST(PaperTablesTest, TheEmbeddedDataFileHoldsThePapersCells) {
  const PaperTables& paper = PaperTables::Embedded();
  // Tables 1-3: 10 rows x 7 columns; Table 4: 7 x 7; Table 5: 6 x 3; Table 6: 6 x 5.
  EXPECT_EQ(paper.cells().size(), 3 * 70 + 49 + 18 + 30);
  const PaperCell* hanoi = paper.Find(1, "ProDG Hanoi", "ViLaIn GPT-4†, two retries");
  ASSERT_NE(hanoi, nullptr);
  EXPECT_EQ(hanoi->figure, "0.890");
  EXPECT_FALSE(hanoi->hosted_vlm);
  const PaperCell* pro = paper.Find(4, "ProDG Blocks", "Symbolizer Gem. 3.1-Pro");
  ASSERT_NE(pro, nullptr);
  EXPECT_EQ(pro->figure, "90.0");
  EXPECT_TRUE(pro->hosted_vlm);
  EXPECT_EQ(paper.Find(6, "Household Simple", "ViPlan-Planner")->figure, "0.08 (0.92)");
  EXPECT_FALSE(paper.Find(1, "PDDLGym Hanoi", "ViLaIn GPT-4†, no retry")->reported());
  EXPECT_EQ(paper.Columns(5), (std::vector<std::string>{"Symbolizer", "Symbolizer + VLM heuristic",
                                                        "Direct VLM plan"}));

  const std::string md =
      paper.Markdown(3, {"this run"},
                     {{"ProDG Hanoi", {"0.5"}, {{"ViLaIn GPT-4†, no retry", "0.029"}}},
                      {"PDDLGym Hanoi", {"1.0"}, {}}});
  EXPECT_THAT(md,
              ::testing::HasSubstr("| ProDG Hanoi | 0.5 | 0.029 / 0.020 | "
                                   "`eval prodg --outputs` / 0.330 | n/r (hosted VLM) / 0.407 |"));
  EXPECT_THAT(md, ::testing::HasSubstr("| PDDLGym Hanoi | 1.0 | not in the paper | not in the "
                                       "paper | n/r (hosted VLM) / 0.412 |"));

  EXPECT_EQ(PaperTables::Parse("1\tProDG Blocks\tcol\t0.9\n").status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(PaperTables::Parse("x\tr\tc\t0.9\thosted-vlm\n").status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(PaperTables::Parse("# only a comment\n\n1\tr\tc\t0.9\thosted-vlm\n")->cells().size(),
            1);
}

}  // namespace
}  // namespace symbolizer::eval
