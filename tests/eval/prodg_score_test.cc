// eval prodg scoring on the real ProDG files and on hand-made perturbations whose expected
// scores are computed by hand below.
#include "client/eval/prodg_score.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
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
    for (const char* key : {"objects_f1_micro", "init_f1_micro", "goal_f1_micro", "objects_f1_macro",
                            "init_f1_macro", "goal_f1_macro", "parsed", "plan_found",
                            "plan_valid_on_truth"}) {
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
  const std::string a = Write("a.pddl", absl::StrCat("(define (problem a) (:domain blocksworld) ",
                                                     kObjects, " (:init ", kInit, ") (:goal (and ",
                                                     kGoal, ")))"));
  // B: upper case and odd whitespace (normalised away), pink_block typed robot (an object error,
  // and the strict parser rejects (ontable pink_block)), one extra init atom.
  const std::string b = Write(
      "b.pddl",
      "(DEFINE (PROBLEM b)\n\t(:DOMAIN blocksworld)\n(:OBJECTS Green_Block YELLOW_BLOCK red_block - "
      "block\n  Pink_Block - ROBOT  robot - robot)\n(:INIT (ONTABLE green_block) (ontable "
      "yellow_block)(ontable red_block) (ontable pink_block) (clear green_block) (clear "
      "yellow_block) (clear red_block) (clear pink_block) (handempty robot) (on green_block "
      "red_block))\n(:goal (AND (on pink_block red_block) (on red_block yellow_block)  (on "
      "yellow_block green_block))))");
  // C: the full truth plus an extra negative goal literal; solvable, and its plan also solves
  // the truth.
  const std::string c = Write(
      "c.pddl", absl::StrCat("(define (problem c) (:domain blocksworld) ", kObjects, " (:init ",
                             kInit, " (clear pink_block)) (:goal (and ", kGoal,
                             " (on yellow_block green_block) (not (clear green_block)))))"));
  // D: not even an s-expression.
  const std::string d = Write("d.pddl", "(define (problem d) (:objects red_block - block");
  const std::vector<ProdgPair> pairs = {{truth, truth}, {a, truth}, {b, truth}, {c, truth}, {d, truth}};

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
  const std::string wrong = Write(
      "wrong.pddl", absl::StrCat("(define (problem w) (:domain blocksworld) ", kObjects, " (:init ",
                                 kInit, " (clear pink_block)) (:goal (and (on green_block pink_block))))"));
  absl::StatusOr<ProdgScore> score = ScoreProdg(Domain("blocksworld"), {{wrong, truth}}, {}, *simulator_);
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

  absl::StatusOr<ProdgScore> bad = ScoreProdg(Domain("blocksworld"), {{truth, missing}}, {}, *simulator_);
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
  EXPECT_EQ(items->objects,
            (std::vector<Object>{{"a", "block"}, {"b", "block"}, {"c", "object"}}));
  EXPECT_EQ(items->init, (std::vector<Atom>{{"on", {"a", "b"}, false}}));
  EXPECT_EQ(items->goal,
            (std::vector<Atom>{{"clear", {"a"}, true}, {"on", {"b", "a"}, false}}));
  EXPECT_FALSE(ExtractProblemItems("(:objects a").ok());
  EXPECT_FALSE(ExtractProblemItems("(domain x)").ok());
}

}  // namespace
}  // namespace symbolizer::eval
