// Hardening of the PDDL path (issue 14): linear-time parsing of very large
// problems, byte order marks and CR line endings, deadlines, cancellation and
// size limits inside parsing and grounding, the one vocabulary validation the
// grounding RPCs share with the parser, bounded and UTF-8 checked file reads.
#include <chrono>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/pddl/grounded_task.h"
#include "core/pddl/pddl.h"
#include "core/task/vocabulary.h"
#include "core/util/file_io.h"
#include "core/util/utf8.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/pddl/pddl_world.h"

namespace symbolizer::pddl {
namespace {

using ::testing::HasSubstr;

constexpr char kDomain[] =
    "(define (domain d) (:types block)\n"
    "  (:predicates (clear ?x - block) (on ?x - block ?y - block))\n"
    "  (:action stack :parameters (?x - block ?y - block)\n"
    "    :precondition (and (clear ?x) (clear ?y))\n"
    "    :effect (and (on ?x ?y) (not (clear ?y)))))\n";

// `n` blocks, each clear in init; the goal names the last one.
std::string ManyObjects(int n) {
  std::string objects, init;
  for (int i = 0; i < n; ++i) {
    absl::StrAppend(&objects, " b", i);
    absl::StrAppend(&init, " (clear b", i, ")");
  }
  return absl::StrCat("(define (problem p) (:domain d) (:objects", objects, " - block)\n (:init",
                      init, ")\n (:goal (clear b", n - 1, ")))\n");
}

absl::StatusCode CodeOf(const absl::Status& s) { return s.code(); }

TEST(PddlHardeningTest, TwoHundredThousandObjectsParseInLinearTime) {
  // Before: Problem::FindObject was a linear scan per name, 200,000 objects
  // never finished.
  absl::StatusOr<Domain> d = ParseDomain(kDomain);
  ASSERT_TRUE(d.ok()) << d.status();
  const std::string text = ManyObjects(200'000);
  const auto start = std::chrono::steady_clock::now();
  absl::StatusOr<Problem> p = ParseProblem(text, *d);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->objects.size(), 200'000u);
  EXPECT_EQ(p->init.size(), 200'000u);
  // Generous: a quadratic parser needs minutes; the linear one well under a
  // second.
  EXPECT_LT(seconds, 30.0);
}

TEST(PddlHardeningTest, ByteOrderMarkAndCrLineEndingsAreAccepted) {
  absl::StatusOr<Domain> d = ParseDomain(kDomain);
  ASSERT_TRUE(d.ok());
  const std::string cr_only =
      "\xEF\xBB\xBF(define (problem p) ; a comment up to the CR\r (:domain d)\r"
      " (:objects a b - block)\r (:init (clear a))\r (:goal (clear b)))\r";
  absl::StatusOr<Problem> p = ParseProblem(cr_only, *d);
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->objects.size(), 2u);
  // Lines counted by CR, CRLF and LF alike.
  absl::StatusOr<Problem> bad =
      ParseProblem("(define (problem p)\r(:domain d)\r\n(:goal (x)))", *d);
  EXPECT_THAT(std::string(bad.status().message()), HasSubstr("problem:3:9: unknown predicate"));
}

TEST(PddlHardeningTest, ParsingAndGroundingHonourDeadlineAndCancellation) {
  absl::StatusOr<Domain> d = ParseDomain(kDomain);
  ASSERT_TRUE(d.ok());
  const std::string text = ManyObjects(3000);
  const StopToken expired{Deadline::In(absl::ZeroDuration()), nullptr};
  EXPECT_EQ(CodeOf(ParseProblem(text, *d, "problem", expired).status()),
            absl::StatusCode::kDeadlineExceeded);
  CancellationFlag flag;
  flag.Cancel();
  EXPECT_EQ(
      CodeOf(
          ParseProblem(text, *d, "problem", StopToken::Of(Deadline::Infinite(), &flag)).status()),
      absl::StatusCode::kCancelled);

  // Grounding 3,000 x 3,000 stack bindings is the slow part: it stops at the
  // deadline.
  absl::StatusOr<Problem> p = ParseProblem(text, *d);
  ASSERT_TRUE(p.ok());
  GroundOptions options;
  options.max_bindings = 1'000'000'000;
  options.stop.deadline = Deadline::In(absl::Milliseconds(200));
  const auto start = std::chrono::steady_clock::now();
  absl::StatusOr<GroundedTask> grounded = Ground(*d, *p, options);
  EXPECT_EQ(CodeOf(grounded.status()), absl::StatusCode::kDeadlineExceeded) << grounded.status();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
}

// Stacking allowed only where the static (canstack ?x ?y) says so, as PDDLGym's domains gate
// every action by a static atom.
constexpr char kGatedDomain[] =
    "(define (domain g) (:types block)\n"
    "  (:predicates (clear ?x - block) (on ?x - block ?y - block)\n"
    "               (canstack ?x - block ?y - block))\n"
    "  (:action stack :parameters (?x - block ?y - block)\n"
    "    :precondition (and (canstack ?x ?y) (clear ?x) (clear ?y))\n"
    "    :effect (and (on ?x ?y) (not (clear ?y)))))\n";

// `n` clear blocks; `chain`: b(i) may be stacked on b(i+1) only, else on nothing.
std::string GatedProblem(int n, bool chain) {
  std::string objects, init;
  for (int i = 0; i < n; ++i) {
    absl::StrAppend(&objects, " b", i);
    absl::StrAppend(&init, " (clear b", i, ")");
    if (chain && i + 1 < n) absl::StrAppend(&init, " (canstack b", i, " b", i + 1, ")");
  }
  return absl::StrCat("(define (problem p) (:domain g) (:objects", objects, " - block)\n (:init",
                      init, ")\n (:goal (clear b0)))\n");
}

TEST(PddlHardeningTest, ActionsThatNoStaticAtomAdmitsGroundWithoutTryingTheirBindings) {
  // Before: the pairs were enumerated and rejected one by one when both were bound, spending
  // nothing from the budget: 12,500 objects took 11.6 s, 25,000 took 45.7 s and 2.26 GB.
  absl::StatusOr<Domain> d = ParseDomain(kGatedDomain);
  ASSERT_TRUE(d.ok()) << d.status();
  absl::StatusOr<Problem> p = ParseProblem(GatedProblem(25'000, false), *d);
  ASSERT_TRUE(p.ok()) << p.status();
  GroundOptions options;
  options.max_binding_visits = 10;  // a parameter no static atom admits takes no object
  absl::StatusOr<GroundedTask> grounded = Ground(*d, *p, options);
  ASSERT_TRUE(grounded.ok()) << grounded.status();
  EXPECT_EQ(grounded->actions().size(), 0u);

  // Where the static atoms admit objects, the pairs they rule out still count: 3,000 x 3,000
  // partial bindings for 2,999 actions are refused at a budget of a million.
  p = ParseProblem(GatedProblem(3'000, true), *d);
  ASSERT_TRUE(p.ok()) << p.status();
  options.max_binding_visits = 1'000'000;
  grounded = Ground(*d, *p, options);
  EXPECT_EQ(CodeOf(grounded.status()), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(grounded.status().message()),
              HasSubstr("more than 1000000 partial bindings of action parameters tried"));
  options.max_binding_visits = 20'000'000;
  grounded = Ground(*d, *p, options);
  ASSERT_TRUE(grounded.ok()) << grounded.status();
  EXPECT_EQ(grounded->actions().size(), 2'999u);
}

TEST(PddlHardeningTest, TaskLimitsFailWithResourceExhaustedNamingTheLimit) {
  sim::CompileBudget budget;
  budget.limits.max_objects = 100;
  absl::StatusOr<std::shared_ptr<const sim::PddlTask>> task =
      sim::PddlTask::Compile(TaskSpec{"pddl", kDomain, ManyObjects(101), ""}, budget);
  EXPECT_EQ(CodeOf(task.status()), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(task.status().message()),
              HasSubstr("101 objects, more than the limit of 100"));
  budget.limits = TaskLimits{};
  budget.limits.max_actions = 50;  // 10 blocks: 90 stack actions
  task = sim::PddlTask::Compile(TaskSpec{"pddl", kDomain, ManyObjects(10), ""}, budget);
  EXPECT_THAT(std::string(task.status().message()), HasSubstr("more than the limit of 50"));
  budget.limits = TaskLimits{};
  EXPECT_TRUE(sim::PddlTask::Compile(TaskSpec{"pddl", kDomain, ManyObjects(10), ""}, budget).ok());
}

Vocabulary Blocks() {
  Vocabulary v;
  v.types = {TypeDef{"block", {}}, TypeDef{"cube", {"block"}}};
  v.predicates = {PredicateDef{"clear", {Parameter{"?x", "block"}}}};
  v.actions = {ActionDef{"pick", {Parameter{"?x", "cube"}}}};
  v.constants = {Object{"table", "object"}};
  return v;
}

TEST(PddlHardeningTest, VocabularyValidationRejectsWhatTheParserRejects) {
  EXPECT_TRUE(Blocks().Validate().ok());
  Vocabulary cyclic = Blocks();
  cyclic.types = {TypeDef{"a", {"b"}}, TypeDef{"b", {"c"}}, TypeDef{"c", {"a"}}};
  EXPECT_THAT(std::string(cyclic.Validate().message()), HasSubstr("cyclic type hierarchy"));
  Vocabulary self = Blocks();
  self.types.push_back(TypeDef{"loop", {"loop"}});
  EXPECT_THAT(std::string(self.Validate().message()), HasSubstr("cyclic type hierarchy"));
  Vocabulary undeclared = Blocks();
  undeclared.types.push_back(TypeDef{"ball", {"sphere"}});
  EXPECT_THAT(std::string(undeclared.Validate().message()),
              HasSubstr("undeclared parent 'sphere'"));
  Vocabulary unknown_param = Blocks();
  unknown_param.predicates.push_back(PredicateDef{"on", {Parameter{"?x", "plate"}}});
  EXPECT_THAT(std::string(unknown_param.Validate().message()), HasSubstr("unknown type 'plate'"));
  Vocabulary duplicate = Blocks();
  duplicate.predicates.push_back(duplicate.predicates[0]);
  EXPECT_THAT(std::string(duplicate.Validate().message()),
              HasSubstr("duplicate predicate 'clear'"));

  const Vocabulary v = Blocks();
  EXPECT_TRUE(v.ValidateObjects({Object{"a", "cube"}, Object{"table", "object"}}).ok());
  EXPECT_THAT(std::string(v.ValidateObjects({Object{"a", "plate"}}).message()),
              HasSubstr("object 'a' has an unknown type 'plate'"));
  EXPECT_THAT(std::string(v.ValidateObjects({Object{"a", "cube"}, Object{"a", "block"}}).message()),
              HasSubstr("duplicate object 'a'"));
  EXPECT_THAT(std::string(v.ValidateObjects({Object{"table", "block"}}).message()),
              HasSubstr("redeclares a constant"));
}

TEST(PddlHardeningTest, FileReadsAreBoundedAndTextIsUtf8) {
  // Before: --problem /dev/zero grew until std::bad_alloc aborted the CLI.
  absl::StatusOr<std::string> zero = ReadFile("/dev/zero", "problem", 1 << 20);
  EXPECT_EQ(CodeOf(zero.status()), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(zero.status().message()),
              HasSubstr("problem file '/dev/zero' is larger than the limit of "
                        "1048576 bytes"));

  EXPECT_EQ(FirstInvalidUtf8("plain ascii"), absl::string_view::npos);
  EXPECT_EQ(FirstInvalidUtf8("caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80"), absl::string_view::npos);
  EXPECT_EQ(FirstInvalidUtf8("ab\xFF"), 2u);
  EXPECT_EQ(FirstInvalidUtf8("\xC0\xAF"), 0u);       // overlong '/'
  EXPECT_EQ(FirstInvalidUtf8("x\xED\xA0\x80"), 1u);  // a surrogate
  EXPECT_EQ(FirstInvalidUtf8("x\xE2\x82"), 1u);      // truncated
  EXPECT_THAT(std::string(CheckUtf8("ok\n\xFE", "problem file 'p'").message()),
              HasSubstr("problem file 'p' is not valid UTF-8 (line 2, byte "
                        "0xfe at offset 3)"));
}

}  // namespace
}  // namespace symbolizer::pddl
