// WriteProblem and the JSON state format: exact text, round trips and rejected inputs.
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "core/pddl/pddl.h"
#include "core/pddl/state_json.h"
#include "core/pddl/writer.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace symbolizer::pddl {
namespace {

using ::testing::HasSubstr;

constexpr char kDomain[] = R"(
(define (domain depot)
  (:requirements :strips :typing)
  (:types crate truck - vehicle place)
  (:constants depot - place)
  (:predicates (at ?x - object ?p - place) (in ?c - crate ?t - vehicle) (ready)))
)";

TEST(PddlWriterTest, WritesGroupedObjectsAndNegatedGoals) {
  std::vector<Object> objects = {{"c1", "crate"}, {"c2", "crate"}, {"t", "truck"}, {"x", "object"}};
  std::vector<Atom> init = {
      {"at", {"c1", "depot"}, false}, {"ready", {}, false}, {"at", {"c2", "depot"}, true}};
  std::vector<Atom> goal = {{"in", {"c1", "t"}, false}, {"at", {"c2", "depot"}, true}};
  std::string text = WriteProblem("depot", "p1", objects, init, goal);
  EXPECT_EQ(text,
            "(define (problem p1)\n"
            "  (:domain depot)\n"
            "  (:objects c1 c2 - crate t - truck x - object)\n"
            "  (:init\n"
            "    (at c1 depot)\n"
            "    (ready))\n"
            "  (:goal (and\n"
            "    (in c1 t)\n"
            "    (not (at c2 depot)))))\n");
  absl::StatusOr<Domain> d = ParseDomain(kDomain);
  ASSERT_TRUE(d.ok()) << d.status();
  absl::StatusOr<Problem> p = ParseProblem(text, *d);
  ASSERT_TRUE(p.ok()) << p.status();
  std::vector<Object> with_constants = {{"depot", "place"}};
  with_constants.insert(with_constants.end(), objects.begin(), objects.end());
  EXPECT_EQ(p->objects, with_constants);
  EXPECT_EQ(p->init, (std::vector<Atom>{init[0], init[1]}));
  EXPECT_EQ(p->GoalLiterals(), goal);
}

TEST(PddlWriterTest, ConstantsMayBeListedAndGoalMayBeEmpty) {
  absl::StatusOr<Domain> d = ParseDomain(kDomain);
  ASSERT_TRUE(d.ok());
  std::vector<Object> objects = {{"depot", "place"}, {"t", "truck"}};
  std::string text = WriteProblem("depot", "p2", objects, {}, {});
  absl::StatusOr<Problem> p = ParseProblem(text, *d);
  ASSERT_TRUE(p.ok()) << p.status() << "\n" << text;
  EXPECT_EQ(p->objects, objects);
  EXPECT_EQ(p->GoalLiterals(), std::vector<Atom>{});
  EXPECT_TRUE(p->init.empty());
}

TEST(PddlWriterTest, PddlNames) {
  EXPECT_TRUE(IsPddlName("green_disk1"));
  EXPECT_TRUE(IsPddlName("a-b"));
  EXPECT_FALSE(IsPddlName(""));
  EXPECT_FALSE(IsPddlName("1a"));
  EXPECT_FALSE(IsPddlName("Red"));
  EXPECT_FALSE(IsPddlName("red block"));
  EXPECT_FALSE(IsPddlName("a)"));
}

TEST(PddlJsonTest, RoundTripAndExactText) {
  absl::StatusOr<Domain> d = ParseDomain(kDomain);
  ASSERT_TRUE(d.ok());
  NamedState s{{{"c1", "crate"}, {"t", "truck"}},
               {{"in", {"c1", "t"}, false}, {"at", {"t", "depot"}, false}}};
  std::string text = StateToJsonText(s);
  EXPECT_EQ(text,
            R"j({"atoms":["(in c1 t)","(at t depot)"],"objects":[{"name":"c1","type":"crate"},)j"
            R"j({"name":"t","type":"truck"}]})j");
  auto back = StateFromJsonText(text, d->vocabulary());
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(*back, s);
  // Case-insensitive names, default type, other atom spellings.
  auto loose = StateFromJsonText(R"j({"objects":[{"name":"C1","type":"Crate"},{"name":"x"}],
                                    "atoms":["at(c1, depot)", "(READY)"]})j",
                                 d->vocabulary());
  ASSERT_TRUE(loose.ok()) << loose.status();
  EXPECT_EQ(loose->objects[0], (Object{"c1", "crate"}));
  EXPECT_EQ(loose->objects[1], (Object{"x", "object"}));
  EXPECT_EQ(loose->atoms[1], (Atom{"ready", {}, false}));
}

TEST(PddlJsonTest, RejectsBadStates) {
  absl::StatusOr<Domain> d = ParseDomain(kDomain);
  ASSERT_TRUE(d.ok());
  const Vocabulary v = d->vocabulary();
  struct Case {
    const char* json;
    const char* message;
  };
  for (const Case& c : std::vector<Case>{
           {"{", "not valid JSON"},
           {"[]", "expected an object"},
           {R"j({"objects":{}})j", "'objects' must be an array"},
           {R"j({"objects":[{"type":"crate"}]})j", "without a string 'name'"},
           {R"j({"objects":[{"name":"c","type":"box"}]})j", "unknown type 'box'"},
           {R"j({"objects":[{"name":"c"},{"name":"c"}]})j", "duplicate object 'c'"},
           {R"j({"objects":[{"name":"red block"}]})j", "not a valid object name"},
           {R"j({"atoms":["(ready)", 3]})j", "each atom must be a string"},
           {R"j({"atoms":["(not (ready))"]})j", "negated atom"},
           {R"j({"atoms":["(flying)"]})j", "unknown predicate 'flying'"},
           {R"j({"objects":[{"name":"c","type":"crate"}],"atoms":["(in c depot)"]})j",
            "expected 'vehicle'"},
           {R"j({"atoms":["(at q depot)"]})j", "unknown object 'q'"},
           {R"j({"atoms":["(ready extra)"]})j", "takes 0 arguments"},
       }) {
    auto s = StateFromJsonText(c.json, v);
    ASSERT_FALSE(s.ok()) << c.json;
    EXPECT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(s.status().message()), HasSubstr(c.message)) << c.json;
  }
}

}  // namespace
}  // namespace symbolizer::pddl
