// Reply parsing and re-validation: what is dropped (with a diagnostic) and what is an error.
#include "core/grounding/vlm/reply_parser.h"

#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/grounding/grounding_test_util.h"

namespace symbolizer::vlm {
namespace {

using ::nlohmann::json;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::SizeIs;

Vocabulary Blocks() {
  return ::symbolizer::testing::LoadDomain(::symbolizer::testing::ProdgDir("blocksworld") +
                                           "/domain.pddl")
      .vocabulary();
}

std::vector<Object> Scene() { return {{"a", "block"}, {"b", "block"}, {"robot", "robot"}}; }

TEST(ReplyParserTest, ObjectsAreNormalisedAndChecked) {
  auto parsed = ParseObjectsReply(R"({"objects":[
      {"name":"Red Block","type":"block"},
      {"name":"robot","type":"robot"},
      {"name":"red_block","type":"robot"},
      {"name":"table","type":"furniture"},
      {"name":"3d","type":"block"},
      {"name":7,"type":"block"},
      {"name":"b","type":"block"}]})",
                                  Blocks());
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_THAT(parsed->objects, ElementsAre(Object{"red_block", "block"}, Object{"robot", "robot"},
                                           Object{"b", "block"}));
  ASSERT_THAT(parsed->diagnostics, SizeIs(4));
  EXPECT_THAT(parsed->diagnostics[0], HasSubstr("duplicate object 'red_block'"));
  EXPECT_THAT(parsed->diagnostics[1], HasSubstr("unknown type 'furniture'"));
  EXPECT_THAT(parsed->diagnostics[2], HasSubstr("not a PDDL name"));
  EXPECT_THAT(parsed->diagnostics[3], HasSubstr("needs string 'name'"));
}

TEST(ReplyParserTest, MalformedRepliesAreInternalErrors) {
  for (const char* text :
       {"", "not json", "{\"objects\": [", "[1,2]", "{\"things\": []}", "{\"objects\": {}}"}) {
    auto parsed = ParseObjectsReply(text, Blocks());
    EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInternal) << text;
  }
  EXPECT_EQ(ParseAtomsReply("{\"on\": [", Blocks(), Scene(), false).status().code(),
            absl::StatusCode::kInternal);
}

TEST(ReplyParserTest, MarkdownFenceIsAccepted) {
  auto parsed = ParseObjectsReply(
      "```json\n{\"objects\":[{\"name\":\"a\",\"type\":\"block\"}]}\n```", Blocks());
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_THAT(parsed->objects, ElementsAre(Object{"a", "block"}));
}

TEST(ReplyParserTest, AtomsAreRecheckedAgainstTheVocabulary) {
  auto parsed = ParseAtomsReply(R"({
      "on": [{"a0":"a","a1":"b"}, {"a0":"a","a1":"a"}, {"a0":"a","a1":"b"}, {"a0":"a"},
             {"a0":"a","a1":"robot"}, {"a0":"a","a1":"zz"}, ["b","a"]],
      "clear": [{"a0":"a"}],
      "handempty": [{"a0":"robot"}],
      "ontable": [{"a0":"b","a1":"a"}],
      "flying": [{"a0":"a"}],
      "holding": "a"})",
                                Blocks(), Scene(), false);
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  std::vector<std::string> atoms;
  for (const Atom& a : parsed->atoms) atoms.push_back(a.ToString());
  // JSON object keys come back sorted: clear, flying, handempty, holding, on, ontable.
  EXPECT_THAT(atoms, ElementsAre("(clear a)", "(handempty robot)", "(on a b)", "(on b a)"));
  std::string all;
  for (const std::string& d : parsed->diagnostics) all += d + "\n";
  EXPECT_THAT(all, HasSubstr("unknown predicate 'flying'"));
  EXPECT_THAT(all, HasSubstr("(on a a): names the same object twice"));
  EXPECT_THAT(all, HasSubstr("duplicate (on a b)"));
  EXPECT_THAT(all, HasSubstr("predicate takes 2 arguments"));  // {"a0":"a"}
  EXPECT_THAT(all, HasSubstr("has type 'robot', expected 'block'"));
  EXPECT_THAT(all, HasSubstr("unknown object 'zz'"));
  EXPECT_THAT(all, HasSubstr("predicate takes 1 arguments"));  // ontable with two
  EXPECT_THAT(all, HasSubstr("'holding': expected an array"));
  EXPECT_THAT(parsed->diagnostics, SizeIs(8));
}

TEST(ReplyParserTest, GoalLiteralsWithNegationAndContradictions) {
  auto parsed = ParseAtomsReply(R"({
      "on": [{"a0":"a","a1":"b","negated":false}],
      "clear": [{"a0":"a","negated":true}, {"a0":"b","negated":false}, {"a0":"b","negated":true}]
      })",
                                Blocks(), Scene(), true);
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  std::vector<std::string> atoms;
  for (const Atom& a : parsed->atoms) atoms.push_back(a.ToString());
  EXPECT_THAT(atoms, ElementsAre("(not (clear a))", "(on a b)"));
  ASSERT_THAT(parsed->diagnostics, SizeIs(1));
  EXPECT_THAT(parsed->diagnostics[0], HasSubstr("contradictory goal (clear b)"));
}

TEST(ReplyParserTest, ZeroArityState) {
  Vocabulary v = ::symbolizer::testing::LoadDomain(::symbolizer::testing::SharedDir() +
                                                   "/data/pddlgym/blocks_operator_actions.pddl")
                     .vocabulary();
  std::vector<Object> objects = {{"a", "block"}};
  auto parsed = ParseAtomsReply(R"({"handempty": true, "handfull": false, "clear": [{"a0":"a"}]})",
                                v, objects, false);
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  std::vector<std::string> atoms;
  for (const Atom& a : parsed->atoms) atoms.push_back(a.ToString());
  EXPECT_THAT(atoms, ElementsAre("(clear a)", "(handempty)"));
  EXPECT_THAT(parsed->diagnostics, IsEmpty());
}

TEST(ReplyParserTest, AnswersRoundTrip) {
  Vocabulary v = Blocks();
  std::vector<Atom> atoms = {{"on", {"a", "b"}}, {"clear", {"a"}}, {"handempty", {"robot"}}};
  json answer = AtomsAnswer(v, {"on", "clear", "handempty", "holding"}, atoms, false);
  EXPECT_EQ(answer["holding"], json::array());
  auto parsed = ParseAtomsReply(answer.dump(), v, Scene(), false);
  ASSERT_TRUE(parsed.ok());
  EXPECT_THAT(parsed->atoms, ::testing::UnorderedElementsAreArray(atoms));
  std::vector<Atom> goal = {{"on", {"a", "b"}}, {"clear", {"b"}, true}};
  auto g = ParseAtomsReply(AtomsAnswer(v, {"on", "clear"}, goal, true).dump(), v, Scene(), true);
  ASSERT_TRUE(g.ok());
  EXPECT_THAT(g->atoms, ::testing::UnorderedElementsAreArray(goal));
  auto o = ParseObjectsReply(ObjectsAnswer(Scene()).dump(), v);
  ASSERT_TRUE(o.ok());
  EXPECT_EQ(o->objects, Scene());
}

}  // namespace
}  // namespace symbolizer::vlm
