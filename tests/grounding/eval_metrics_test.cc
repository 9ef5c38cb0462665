// Grounding F1: strict vs lenient matching, empty-truth conventions, per-domain macro averages,
// and the markdown / JSON renderings.
#include <string>
#include <vector>

#include "core/eval/grounding_metrics.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace symbolizer::eval {
namespace {

using ::testing::DoubleNear;
using ::testing::HasSubstr;

Atom A(const std::string& text) { return *ParseAtom(text); }

TEST(GroundingMetricsTest, ObjectsStrictAndLenient) {
  std::vector<Object> truth = {{"red", "block"}, {"blue", "block"}, {"robot", "robot"}};
  std::vector<Object> pred = {{"Red", "block"},
                              {"blue", "block"},
                              {"robot", "object"},
                              {"blue", "block"}};  // duplicate ignored
  Prf strict = ScoreObjects(pred, truth, Matching::kStrict);
  EXPECT_EQ(strict.true_positives, 1);  // only blue: "Red" differs in case, robot in type
  EXPECT_EQ(strict.predicted, 3);
  EXPECT_DOUBLE_EQ(strict.precision, 1.0 / 3);
  EXPECT_DOUBLE_EQ(strict.recall, 1.0 / 3);
  Prf lenient = ScoreObjects(pred, truth, Matching::kLenient);
  EXPECT_EQ(lenient.true_positives, 2);
  EXPECT_DOUBLE_EQ(lenient.f1, 2.0 / 3);
}

TEST(GroundingMetricsTest, LenientPermutationInflatesRecallOnly) {
  std::vector<Atom> truth = {A("(on a b)"), A("(clear a)")};
  std::vector<Atom> pred = {A("(on b a)"), A("(clear a)")};
  Prf strict = ScoreAtoms(pred, truth, Matching::kStrict);
  EXPECT_DOUBLE_EQ(strict.precision, 0.5);
  EXPECT_DOUBLE_EQ(strict.recall, 0.5);
  EXPECT_DOUBLE_EQ(strict.f1, 0.5);
  Prf lenient = ScoreAtoms(pred, truth, Matching::kLenient);
  EXPECT_DOUBLE_EQ(lenient.precision, 0.5);  // the swapped atom stays a false positive
  EXPECT_DOUBLE_EQ(lenient.recall, 1.0);
  EXPECT_THAT(lenient.f1, DoubleNear(2.0 / 3, 1e-12));
}

TEST(GroundingMetricsTest, NegationIsPartOfAGoalLiteral) {
  std::vector<Atom> truth = {A("(not (clear c))"), A("(on a b)")};
  std::vector<Atom> pred = {A("(clear c)"), A("(on a b)")};
  EXPECT_DOUBLE_EQ(ScoreAtoms(pred, truth, Matching::kStrict).f1, 0.5);
  EXPECT_DOUBLE_EQ(ScoreAtoms(pred, truth, Matching::kLenient).recall, 0.5);
}

TEST(GroundingMetricsTest, EmptyConventions) {
  EXPECT_DOUBLE_EQ(ScoreAtoms({}, {}, Matching::kStrict).f1, 1.0);
  EXPECT_DOUBLE_EQ(ScoreAtoms({A("(p)")}, {}, Matching::kStrict).f1, 0.0);
  Prf nothing = ScoreAtoms({}, {A("(p)")}, Matching::kStrict);
  EXPECT_DOUBLE_EQ(nothing.precision, 0.0);
  EXPECT_DOUBLE_EQ(nothing.f1, 0.0);
}

TEST(GroundingMetricsTest, MacroAveragesPerDomainAndRendering) {
  GroundingSample perfect{
      "blocks",         "p1", {{"a", "block"}}, {{"a", "block"}}, {A("(clear a)")},
      {A("(clear a)")}, true, {A("(on a b)")},  {A("(on a b)")}};
  GroundingSample half = perfect;
  half.instance = "p2";
  half.atoms = {A("(clear a)"), A("(ontable a)")};  // P 0.5, R 1 -> F1 2/3
  half.has_goal = false;
  GroundingSample other = perfect;
  other.domain = "hanoi";
  other.objects = {};
  std::vector<InstanceScore> scores = {ScoreSample(perfect), ScoreSample(half), ScoreSample(other)};
  std::vector<DomainSummary> summary = SummarizeByDomain(scores);
  ASSERT_EQ(summary.size(), 3u);
  EXPECT_EQ(summary[0].domain, "blocks");
  EXPECT_EQ(summary[0].instances, 2);
  EXPECT_THAT(summary[0].atoms.f1, DoubleNear((1.0 + 2.0 / 3) / 2, 1e-12));
  EXPECT_EQ(summary[0].goal.count, 1);  // p2 had no goal
  EXPECT_DOUBLE_EQ(summary[0].goal.f1, 1.0);
  EXPECT_EQ(summary[1].domain, "hanoi");
  EXPECT_DOUBLE_EQ(summary[1].objects.f1, 0.0);
  EXPECT_EQ(summary[2].domain, "all");
  EXPECT_EQ(summary[2].instances, 3);
  EXPECT_THAT(summary[2].objects.f1, DoubleNear(2.0 / 3, 1e-12));

  std::string table = GroundingMarkdownTable(summary);
  EXPECT_THAT(table, HasSubstr("| domain | n | objects F1 | atoms F1 | goal F1 |"));
  EXPECT_THAT(table, HasSubstr("| blocks | 2 | 1.000 | 0.833 | 1.000 |"));
  EXPECT_THAT(table, HasSubstr("| hanoi | 1 | 0.000 | 1.000 | 1.000 |"));
  nlohmann::json report = GroundingReportJson(summary, scores);
  EXPECT_EQ(report["domains"].size(), 3u);
  EXPECT_EQ(report["instances"].size(), 3u);
  EXPECT_DOUBLE_EQ(report["domains"][0]["strict"]["atoms"]["f1"].get<double>(),
                   summary[0].atoms.f1);
  EXPECT_FALSE(report["instances"][1]["strict"].contains("goal"));
}

}  // namespace
}  // namespace symbolizer::eval
