// Parser tests: accepted constructs, and exact "<source>:<line>:<col>:" positions for
// malformed input.
#include <string>

#include "absl/status/status.h"
#include "core/pddl/pddl.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace symbolizer::pddl {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr char kDomain[] = R"(; a comment line
(define (domain Shop)
  (:requirements :strips :typing :negative-preconditions :equality :adl :action-costs)
  (:types crate pallet - surface surface - place truck)
  (:constants depot - place)
  (:predicates (at ?x - object ?p - place) (clear ?s - surface) (empty ?t - truck)
               (loaded ?c - crate ?t - truck))
  (:functions (total-cost) - number)
  (:action Load
    :parameters (?c - crate ?t - truck ?p - place)
    :precondition (and (at ?c ?p) (at ?t ?p) (not (= ?p depot))
                       (or (empty ?t) (exists (?d - crate) (loaded ?d ?t)))
                       (forall (?s - surface) (imply (at ?s ?p) (clear ?s))))
    :effect (and (not (at ?c ?p)) (loaded ?c ?t) (not (empty ?t))
                 (forall (?s - surface) (when (at ?s ?p) (clear ?s)))
                 (increase (total-cost) 1))))
)";

TEST(PddlParserTest, ParsesTypesConstantsAndAdl) {
  absl::StatusOr<Domain> d = ParseDomain(kDomain, "shop.pddl");
  ASSERT_TRUE(d.ok()) << d.status();
  EXPECT_EQ(d->name, "shop");
  ASSERT_EQ(d->types.size(), 5u);
  EXPECT_EQ(d->types[0].name, "crate");
  EXPECT_EQ(d->types[0].parents, std::vector<std::string>{"surface"});
  EXPECT_TRUE(d->IsSubtype("pallet", "place"));
  EXPECT_TRUE(d->IsSubtype("truck", "object"));
  EXPECT_FALSE(d->IsSubtype("truck", "place"));
  ASSERT_EQ(d->constants.size(), 1u);
  EXPECT_EQ(d->constants[0], (Object{"depot", "place"}));
  ASSERT_EQ(d->actions.size(), 1u);
  EXPECT_EQ(d->actions[0].name, "load");
  Vocabulary v = d->vocabulary();
  ASSERT_EQ(v.actions.size(), 1u);
  EXPECT_EQ(v.actions[0].params.size(), 3u);
  EXPECT_EQ(v.actions[0].params[1].type, "truck");
  EXPECT_EQ(v.predicates.size(), 4u);
}

TEST(PddlParserTest, ProblemGoalLiteralsAndClosedWorldInit) {
  absl::StatusOr<Domain> d = ParseDomain(kDomain);
  ASSERT_TRUE(d.ok()) << d.status();
  absl::StatusOr<Problem> p = ParseProblem(R"(
    (define (problem P1) (:domain shop)
      (:objects C1 C2 - crate T - truck)
      (:init (at c1 depot) (not (empty t)) (= (total-cost) 0) (at C1 depot))
      (:goal (and (loaded c1 t) (not (at c2 depot))))
      (:metric minimize (total-cost))))",
                                           *d);
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->name, "p1");
  ASSERT_EQ(p->objects.size(), 4u);  // depot first
  EXPECT_EQ(p->objects[0].name, "depot");
  EXPECT_EQ(p->init, (std::vector<Atom>{{"at", {"c1", "depot"}, false}}));
  auto goal = p->GoalLiterals();
  ASSERT_TRUE(goal.has_value());
  EXPECT_EQ(*goal,
            (std::vector<Atom>{{"loaded", {"c1", "t"}, false}, {"at", {"c2", "depot"}, true}}));
  absl::StatusOr<Problem> q = ParseProblem(
      "(define (problem q) (:domain shop) (:objects c - crate t - truck)"
      " (:goal (or (loaded c t) (empty t))))",
      *d);
  ASSERT_TRUE(q.ok()) << q.status();
  EXPECT_FALSE(q->GoalLiterals().has_value());
  absl::StatusOr<Problem> nested = ParseProblem(
      "(define (problem n) (:domain shop) (:objects c - crate t - truck)"
      " (:goal (and (and (loaded c t)) () (not (empty t)))))",
      *d);
  ASSERT_TRUE(nested.ok()) << nested.status();
  EXPECT_EQ(nested->GoalLiterals(),
            (std::vector<Atom>{{"loaded", {"c", "t"}, false}, {"empty", {"t"}, true}}));
  absl::StatusOr<Problem> single = ParseProblem(
      "(define (problem s) (:domain shop) (:objects t - truck) (:goal (not (empty t))))", *d);
  ASSERT_TRUE(single.ok()) << single.status();
  EXPECT_EQ(single->GoalLiterals(), (std::vector<Atom>{{"empty", {"t"}, true}}));
}

struct BadCase {
  const char* name;
  const char* text;
  const char* expected_prefix;  // "<source>:<line>:<col>: ..." start
};

constexpr char kTinyHead[] =
    "(define (domain t)\n"
    "  (:types block)\n"
    "  (:predicates (on ?x - block ?y - block) (clear ?x - block))\n";

class BadDomainTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadDomainTest, ReportsPosition) {
  const BadCase& c = GetParam();
  absl::StatusOr<Domain> d = ParseDomain(c.text, "d.pddl");
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(d.status().message()), StartsWith(c.expected_prefix));
}

const std::string kUnknownPred = std::string(kTinyHead) +
                                 "  (:action a :parameters (?x - block)\n"
                                 "    :precondition (and (clear ?x) (onn ?x ?x))))\n";
const std::string kArity = std::string(kTinyHead) +
                           "  (:action a :parameters (?x - block)\n"
                           "    :effect (on ?x)))\n";
const std::string kUnknownType =
    std::string(kTinyHead) + "  (:action a :parameters (?x - blok)))\n";
const std::string kUnknownVar = std::string(kTinyHead) +
                                "  (:action a :parameters (?x - block)\n"
                                "    :effect (and (clear ?x) (clear ?y))))\n";
const std::string kDupAction = std::string(kTinyHead) +
                               "  (:action a :parameters ())\n"
                               "  (:action a :parameters ()))\n";
const std::string kDupParam =
    std::string(kTinyHead) + "  (:action a :parameters (?x ?x - block)))\n";
const std::string kDurative = std::string(kTinyHead) + "  (:durative-action a))\n";
const std::string kDerived = std::string(kTinyHead) + "  (:derived (clear ?x) (on ?x ?x)))\n";
const std::string kNumericEffect = std::string(kTinyHead) +
                                   "  (:action a :parameters ()\n"
                                   "    :effect (increase (fuel) 2)))\n";
const std::string kUnknownConstant = std::string(kTinyHead) +
                                     "  (:action a :parameters ()\n"
                                     "    :effect (clear table)))\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, BadDomainTest,
    ::testing::Values(
        BadCase{"Unbalanced", "(define (domain d)\n  (:predicates (p ?x)\n",
                "d.pddl:2:3: unbalanced"},
        BadCase{"Empty", "  ; nothing\n", "d.pddl:2:1: empty input"},
        BadCase{"StrayChar", "(define (domain d)\n  (:predicates {p}))",
                "d.pddl:2:16: unexpected character '{'"},
        BadCase{"Trailing", "(define (domain d))\n)", "d.pddl:2:1: unexpected text"},
        BadCase{"NotDefine", "(domain d)", "d.pddl:1:1: expected '(define"},
        BadCase{"BadRequirement", "(define (domain d)\n (:requirements :strips :fluents))",
                "d.pddl:2:25: unsupported requirement ':fluents'"},
        BadCase{"Either", "(define (domain d)\n (:types a - (either b c)))",
                "d.pddl:2:14: unsupported construct 'either'"},
        BadCase{"DupPredicate", "(define (domain d)\n (:predicates (p) (q)\n   (p ?x)))",
                "d.pddl:3:5: duplicate predicate 'p'"},
        BadCase{"DupType", "(define (domain d)\n (:types a b a))",
                "d.pddl:2:14: duplicate type 'a'"},
        BadCase{"Functions", "(define (domain d)\n (:functions (fuel ?x)))",
                "d.pddl:2:14: unsupported construct: numeric fluents"},
        BadCase{"UnknownPredicate", kUnknownPred.c_str(), "d.pddl:5:36: unknown predicate 'onn'"},
        BadCase{"Arity", kArity.c_str(), "d.pddl:5:14: predicate 'on' takes 2 arguments, got 1"},
        BadCase{"UnknownType", kUnknownType.c_str(), "d.pddl:4:32: unknown type 'blok'"},
        BadCase{"UnknownVariable", kUnknownVar.c_str(), "d.pddl:5:36: unknown variable '?y'"},
        BadCase{"DupAction", kDupAction.c_str(), "d.pddl:5:12: duplicate action 'a'"},
        BadCase{"DupParameter", kDupParam.c_str(), "d.pddl:4:30: duplicate parameter '?x'"},
        BadCase{"Durative", kDurative.c_str(),
                "d.pddl:4:4: unsupported construct ':durative-action'"},
        BadCase{"Derived", kDerived.c_str(), "d.pddl:4:4: unsupported construct ':derived'"},
        BadCase{"NumericEffect", kNumericEffect.c_str(),
                "d.pddl:5:14: unsupported construct: numeric effect"},
        BadCase{"UnknownConstant", kUnknownConstant.c_str(),
                "d.pddl:5:20: unknown constant 'table'"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return std::string(info.param.name); });

class BadProblemTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadProblemTest, ReportsPosition) {
  absl::StatusOr<Domain> d = ParseDomain(std::string(kTinyHead) + ")");
  ASSERT_TRUE(d.ok()) << d.status();
  const BadCase& c = GetParam();
  absl::StatusOr<Problem> p = ParseProblem(c.text, *d, "p.pddl");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(p.status().message()), StartsWith(c.expected_prefix));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadProblemTest,
    ::testing::Values(
        BadCase{"UnknownObject",
                "(define (problem p) (:domain t)\n (:objects a - block)\n (:init (on a b))\n "
                "(:goal (clear a)))",
                "p.pddl:3:15: unknown object 'b'"},
        BadCase{"WrongType",
                "(define (problem p) (:domain t)\n (:objects a - block x)\n (:init (clear x))\n "
                "(:goal (clear a)))",
                "p.pddl:3:16: argument 1 'x' of 'clear' has type 'object', expected 'block'"},
        BadCase{"UnknownGoalPredicate",
                "(define (problem p) (:domain t)\n (:objects a - block)\n (:goal (and (clear a)\n  "
                " (holding a))))",
                "p.pddl:4:5: unknown predicate 'holding'"},
        BadCase{
            "DupObject",
            "(define (problem p) (:domain t)\n (:objects a b - block a - block)\n (:goal (and)))",
            "p.pddl:2:24: duplicate object 'a'"},
        BadCase{"UnknownObjectType",
                "(define (problem p) (:domain t)\n (:objects a - cube)\n (:goal (and)))",
                "p.pddl:2:16: unknown type 'cube'"},
        BadCase{"NoGoal", "(define (problem p) (:domain t)\n (:objects a - block))",
                "p.pddl:1:1: problem has no ':goal'"},
        BadCase{"NumericGoal", "(define (problem p) (:domain t)\n (:goal (< 1 2)))",
                "p.pddl:2:10: unsupported construct: numeric comparison"},
        BadCase{"Section", "(define (problem p) (:domain t)\n (:objekts a))",
                "p.pddl:2:3: unknown problem section ':objekts'"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return std::string(info.param.name); });

TEST(PddlParserTest, DeepNestingIsAnErrorNotACrash) {
  std::string text = "(define (problem p) (:domain t) (:goal ";
  for (int i = 0; i < 100000; ++i) text += "(not ";
  absl::StatusOr<Domain> d = ParseDomain(std::string(kTinyHead) + ")");
  ASSERT_TRUE(d.ok());
  absl::StatusOr<Problem> p = ParseProblem(text, *d, "p.pddl");
  ASSERT_FALSE(p.ok());
  EXPECT_THAT(std::string(p.status().message()), HasSubstr("nested too deeply"));
}

TEST(PddlParserTest, ProblemNamingAnotherDomainIsRejected) {
  absl::StatusOr<Domain> d = ParseDomain(std::string(kTinyHead) + ")");
  ASSERT_TRUE(d.ok());
  absl::StatusOr<Problem> p = ParseProblem(
      "(define (problem p) (:domain other) (:objects a - block) (:goal (clear a)))", *d);
  EXPECT_EQ(p.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(p.status().message()),
              HasSubstr("problem:1:30: the problem is for domain 'other', but the domain is 't'"));
  absl::StatusOr<Problem> same =
      ParseProblem("(define (problem p) (:domain t) (:objects a - block) (:goal (clear a)))", *d);
  ASSERT_TRUE(same.ok()) << same.status();
  EXPECT_EQ(same->domain_name, "t");
}

}  // namespace
}  // namespace symbolizer::pddl
