// Round trips core <-> symbolizer.v1 for every converted type, and rejection of malformed wire
// input (wrong state sizes, out-of-range ids, inconsistent successor offsets).
#include "proto/convert/convert.h"

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace symbolizer::convert {
namespace {

using ::testing::HasSubstr;

Vocabulary BlocksVocabulary() {
  Vocabulary v;
  v.domain_name = "blocks";
  v.types = {TypeDef{"block", {}}, TypeDef{"robot", {}}, TypeDef{"big", {"block"}}};
  v.predicates = {PredicateDef{"on", {Parameter{"?x", "block"}, Parameter{"?y", "block"}}},
                  PredicateDef{"handempty", {Parameter{"?r", "robot"}}}};
  v.actions = {ActionDef{"stack", {Parameter{"?x", "block"}, Parameter{"?y", "block"}}}};
  v.constants = {Object{"table", "object"}};
  return v;
}

TaskInfo BigTask() {
  TaskInfo info;
  info.problem_name = "p";
  info.vocabulary = BlocksVocabulary();
  info.objects = {Object{"a", "block"}, Object{"b", "block"}};
  for (int i = 0; i < 130; ++i) info.atoms.push_back(Atom{absl::StrCat("p", i), {"a"}, false});
  info.actions = {GroundAction{"stack", {"a", "b"}}, GroundAction{"stack", {"b", "a"}}};
  info.goal = {GoalLiteral{3, true}, GoalLiteral{129, false}};
  info.initial = State(info.atoms.size());
  info.initial.Set(0);
  info.initial.Set(64);
  info.initial.Set(129);
  info.initial.snapshot = std::string("\x00\x01snap", 6);
  info.static_atoms = {1, 70, 128};
  info.mutex_groups = {{2, 3, 4}, {100, 5}};
  info.BuildIndex();
  return info;
}

TEST(ConvertTest, AtomAndActionRoundTrip) {
  Atom atom{"on", {"a", "b"}, true};
  v1::Atom wire;
  ToProto(atom, &wire);
  EXPECT_EQ(wire.predicate(), "on");
  EXPECT_TRUE(wire.negated());
  EXPECT_EQ(FromProto(wire), atom);

  GroundAction action{"unstack", {"a", "b"}};
  v1::Action wire_action;
  ToProto(action, &wire_action);
  EXPECT_EQ(FromProto(wire_action), action);
}

TEST(ConvertTest, EmptyTypeReadsAsObject) {
  v1::Object o;
  o.set_name("x");
  EXPECT_EQ(FromProto(o).type, "object");
}

TEST(ConvertTest, VocabularyRoundTrip) {
  Vocabulary v = BlocksVocabulary();
  v1::Vocabulary wire;
  ToProto(v, &wire);
  EXPECT_EQ(wire.types_size(), 3);
  EXPECT_EQ(wire.predicates(0).params(1).type(), "block");
  EXPECT_EQ(FromProto(wire), v);
}

TEST(ConvertTest, BitsAreLittleEndianWords) {
  std::string bytes;
  AppendBits(std::vector<uint64_t>{0x0102030405060708ull, 1}, &bytes);
  ASSERT_EQ(bytes.size(), 16u);
  EXPECT_EQ(static_cast<unsigned char>(bytes[0]), 0x08);
  EXPECT_EQ(static_cast<unsigned char>(bytes[7]), 0x01);
  EXPECT_EQ(static_cast<unsigned char>(bytes[8]), 0x01);
  std::vector<uint64_t> back;
  ASSERT_TRUE(ReadBits(bytes, 2, "x", &back).ok());
  EXPECT_EQ(back, (std::vector<uint64_t>{0x0102030405060708ull, 1}));
  EXPECT_EQ(ReadBits(bytes, 3, "x", &back).code(), absl::StatusCode::kInvalidArgument);
}

TEST(ConvertTest, StateRoundTripAndSizeCheck) {
  TaskInfo info = BigTask();
  v1::State wire;
  ToProtoWithAtoms(info, info.initial.view(), &wire);
  EXPECT_EQ(wire.bits().size(), 3u * 8);
  EXPECT_EQ(wire.atoms_size(), 3);
  absl::StatusOr<State> back = FromProto(wire, info.words_per_state());
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(*back, info.initial);
  absl::StatusOr<State> wrong = FromProto(wire, 2);
  EXPECT_EQ(wrong.status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(ConvertTest, StateFromReadableAtoms) {
  TaskInfo info = BigTask();
  v1::State wire;
  ToProto(Atom{"p64", {"a"}, false}, wire.add_atoms());
  absl::StatusOr<State> state = FromProto(wire, info.words_per_state(), &info);
  ASSERT_TRUE(state.ok()) << state.status();
  EXPECT_TRUE(state->Has(64));
  EXPECT_EQ(state->TrueAtoms().size(), 1u);
  EXPECT_FALSE(FromProto(wire, info.words_per_state()).ok());  // needs the task
  ToProto(Atom{"nope", {}, false}, wire.add_atoms());
  EXPECT_EQ(FromProto(wire, info.words_per_state(), &info).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(ConvertTest, TaskInfoRoundTrip) {
  TaskInfo info = BigTask();
  v1::TaskInfo wire;
  ToProto(info, &wire);
  absl::StatusOr<TaskInfo> back = FromProto(wire);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->problem_name, "p");
  EXPECT_EQ(back->vocabulary, info.vocabulary);
  EXPECT_EQ(back->objects, info.objects);
  EXPECT_EQ(back->atoms, info.atoms);
  EXPECT_EQ(back->actions, info.actions);
  EXPECT_EQ(back->goal, info.goal);
  EXPECT_EQ(back->initial, info.initial);
  EXPECT_EQ(back->static_atoms, info.static_atoms);
  EXPECT_EQ(back->mutex_groups, info.mutex_groups);
  // The name index is rebuilt.
  EXPECT_EQ(back->FindAction(GroundAction{"stack", {"b", "a"}}), std::optional<ActionId>(1));
  EXPECT_EQ(back->FindAtom(Atom{"p129", {"a"}, false}), std::optional<AtomId>(129));
}

TEST(ConvertTest, TaskInfoRejectsBadGoalAndState) {
  TaskInfo info = BigTask();
  v1::TaskInfo wire;
  ToProto(info, &wire);
  v1::TaskInfo bad_goal = wire;
  bad_goal.mutable_goal(0)->set_atom(130);
  EXPECT_THAT(std::string(FromProto(bad_goal).status().message()), HasSubstr("goal atom id 130"));
  v1::TaskInfo bad_state = wire;
  bad_state.mutable_initial()->mutable_bits()->resize(8);
  EXPECT_EQ(FromProto(bad_state).status().code(), absl::StatusCode::kInvalidArgument);
  v1::TaskInfo bad_static = wire;
  bad_static.set_static_atoms(2, 130);
  EXPECT_THAT(std::string(FromProto(bad_static).status().message()),
              HasSubstr("static atom id 130"));
  bad_static.set_static_atoms(2, 70);  // not ascending
  EXPECT_EQ(FromProto(bad_static).status().code(), absl::StatusCode::kInvalidArgument);
  v1::TaskInfo bad_group = wire;
  bad_group.mutable_mutex_groups(1)->set_atoms(0, 130);
  EXPECT_THAT(std::string(FromProto(bad_group).status().message()),
              HasSubstr("mutex group atom id 130"));
  bad_group.mutable_mutex_groups(1)->set_atoms(0, 3);  // in the first group too
  EXPECT_EQ(FromProto(bad_group).status().code(), absl::StatusCode::kInvalidArgument);
}

// Replies about a task of 128 atoms (two full words) and 2 actions.
constexpr TaskBounds kTwoWords{128, 2};

ExpandResult TwoParents() {
  ExpandResult r;
  r.Clear(2);
  r.Add(0, std::vector<uint64_t>{1, 2}, "s0");
  r.Add(1, std::vector<uint64_t>{3, 4}, "s1");
  r.EndParent();
  r.EndParent();  // the second parent has no successors
  return r;
}

TEST(ConvertTest, ExpandRoundTrip) {
  ExpandResult r = TwoParents();
  v1::ExpandResponse wire;
  ToProto(r, &wire);
  EXPECT_EQ(wire.bits().size(), 2u * 2 * 8);
  ExpandResult back;
  ASSERT_TRUE(FromProto(wire, 2, kTwoWords, back).ok());
  EXPECT_EQ(back.begin, r.begin);
  EXPECT_EQ(back.action, r.action);
  EXPECT_EQ(back.bits, r.bits);
  EXPECT_EQ(back.snapshots, r.snapshots);
  EXPECT_EQ(back.successor(1).snapshot, "s1");
}

TEST(ConvertTest, ExpandRejectsInconsistentReplies) {
  v1::ExpandResponse wire;
  ToProto(TwoParents(), &wire);
  ExpandResult out;
  EXPECT_FALSE(FromProto(wire, 3, kTwoWords, out).ok());              // parent count
  EXPECT_FALSE(FromProto(wire, 2, TaskBounds{3 * 64, 2}, out).ok());  // words per state
  EXPECT_FALSE(FromProto(wire, 2, TaskBounds{128, 1}, out).ok());     // action id 1 out of range
  v1::ExpandResponse bad = wire;
  bad.set_begin(1, 5);
  EXPECT_FALSE(FromProto(bad, 2, kTwoWords, out).ok());
  bad = wire;
  bad.mutable_bits()->pop_back();
  EXPECT_FALSE(FromProto(bad, 2, kTwoWords, out).ok());
  bad = wire;
  bad.add_snapshots("extra");
  EXPECT_FALSE(FromProto(bad, 2, kTwoWords, out).ok());
}

// Sub-batches answered separately and appended in order equal the whole batch answered at once.
TEST(ConvertTest, AppendedSubBatchesEqualTheWholeBatch) {
  const ExpandResult whole = TwoParents();
  ExpandResult first, second;
  first.Clear(2);
  second.Clear(2);
  for (ExpandResult* part : {&first, &second}) {
    const size_t parent = part == &first ? 0 : 1;
    for (uint32_t j = whole.begin[parent]; j < whole.begin[parent + 1]; ++j) {
      const StateView s = whole.successor(j);
      part->Add(whole.action[j], s.bits, std::string(s.snapshot));
    }
    part->EndParent();
  }
  v1::ExpandResponse a, b;
  ToProto(first, &a);
  ToProto(second, &b);
  ExpandResult merged;
  merged.Clear(2);
  ASSERT_TRUE(AppendFromProto(a, 1, kTwoWords, merged).ok());
  ASSERT_TRUE(AppendFromProto(b, 1, kTwoWords, merged).ok());
  EXPECT_EQ(merged.begin, whole.begin);
  EXPECT_EQ(merged.action, whole.action);
  EXPECT_EQ(merged.bits, whole.bits);
  EXPECT_EQ(merged.snapshots, whole.snapshots);
  EXPECT_FALSE(AppendFromProto(a, 2, kTwoWords, merged).ok());  // parent count
}

// Successors sent as the atoms they flip against their parents come back bit for bit, in a few
// bytes; malformed flips are INVALID_ARGUMENT.
TEST(ConvertTest, ExpandAsFlipsRoundTrip) {
  const std::vector<uint64_t> p0 = {0b1011, uint64_t{1} << 63}, p1 = {0, 0};
  const std::vector<StateView> parents = {StateView{p0, ""}, StateView{p1, ""}};
  ExpandResult r;
  r.Clear(2);
  r.Add(0, std::vector<uint64_t>{0b0111, uint64_t{1} << 63}, "");  // atoms 2 and 3 flip
  r.Add(1, p0, "");                                                // nothing flips
  r.EndParent();
  r.Add(1, std::vector<uint64_t>{1, (uint64_t{1} << 63) | 2}, "");  // atoms 0, 65, 127
  r.EndParent();
  v1::ExpandResponse wire;
  AppendToProto(r, &wire, parents);
  EXPECT_TRUE(wire.bits().empty());
  EXPECT_EQ(wire.flips(), std::string("\x02\x02\x00\x00\x03\x00\x40\x3d", 8));
  ExpandResult back;
  back.Clear(2);
  ASSERT_TRUE(AppendFromProto(wire, 2, kTwoWords, back, parents).ok());
  EXPECT_EQ(back.begin, r.begin);
  EXPECT_EQ(back.action, r.action);
  EXPECT_EQ(back.bits, r.bits);

  back.Clear(2);
  EXPECT_FALSE(AppendFromProto(wire, 2, kTwoWords, back).ok());  // flips without the parents
  v1::ExpandResponse bad = wire;
  bad.mutable_flips()->pop_back();
  back.Clear(2);
  EXPECT_FALSE(AppendFromProto(bad, 2, kTwoWords, back, parents).ok());  // cut off
  bad = wire;
  (*bad.mutable_flips())[7] = 0x3e;  // atom 128 of a 128-atom state
  back.Clear(2);
  EXPECT_FALSE(AppendFromProto(bad, 2, kTwoWords, back, parents).ok());
  bad = wire;
  bad.mutable_flips()->push_back(0);
  back.Clear(2);
  EXPECT_FALSE(AppendFromProto(bad, 2, kTwoWords, back, parents).ok());  // bytes left over
  bad = wire;
  bad.set_bits(std::string(16, '\0'));
  back.Clear(2);
  EXPECT_FALSE(AppendFromProto(bad, 2, kTwoWords, back, parents).ok());  // both forms
}

// A replica is trusted with nothing: a successor with a bit beyond the task's atoms (the last
// word's padding), in either form, is refused before it reaches the search, whose tables are
// sized by the atoms. Before, flips were bounded by the words and bits not at all.
TEST(ConvertTest, ExpandRefusesPaddingBitsInBothForms) {
  const TaskBounds task{100, 2};  // atoms 100..127 of the second word are padding
  const std::vector<uint64_t> parent = {0, 0};
  const std::vector<StateView> parents = {StateView{parent, ""}};
  ExpandResult r;
  r.Clear(2);
  r.Add(0, std::vector<uint64_t>{0, uint64_t{1} << (100 - 64)}, "");  // atom 100
  r.EndParent();
  v1::ExpandResponse bits, flips;
  AppendToProto(r, &bits);
  AppendToProto(r, &flips, parents);
  ExpandResult out;
  EXPECT_THAT(std::string(FromProto(bits, 1, task, out).message()),
              HasSubstr("beyond the task's 100 atoms"));
  out.Clear(2);
  EXPECT_THAT(std::string(AppendFromProto(flips, 1, task, out, parents).message()),
              HasSubstr("beyond the task's 100 atoms"));
  // Atom 99 is the task's last: accepted in both forms.
  r.Clear(2);
  r.Add(0, std::vector<uint64_t>{0, uint64_t{1} << (99 - 64)}, "");
  r.EndParent();
  bits.Clear();
  flips.Clear();
  AppendToProto(r, &bits);
  AppendToProto(r, &flips, parents);
  EXPECT_TRUE(FromProto(bits, 1, task, out).ok());
  out.Clear(2);
  EXPECT_TRUE(AppendFromProto(flips, 1, task, out, parents).ok());
  EXPECT_EQ(out.bits, r.bits);
}

// Successors beyond the receiving result's budget are refused before they are unpacked: a
// 10-byte flips reply would otherwise become megabytes of states.
TEST(ConvertTest, ExpandRefusesRepliesBeyondTheBudget) {
  ExpandResult r;
  r.Clear(2);
  for (int j = 0; j < 10; ++j) r.Add(0, std::vector<uint64_t>{0, 0}, "");
  r.EndParent();
  v1::ExpandResponse wire;
  ToProto(r, &wire);
  ExpandResult out;
  out.budget.max_successors = 9;
  absl::Status status = FromProto(wire, 1, kTwoWords, out);
  EXPECT_EQ(status.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(out.exhausted, ExpandResult::Exhausted::kSuccessors);
  out.budget.max_successors = 10;
  out.budget.max_bytes = 10 * 16 - 1;
  EXPECT_EQ(FromProto(wire, 1, kTwoWords, out).code(), absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(out.exhausted, ExpandResult::Exhausted::kBytes);
  out.budget.max_bytes = 10 * 16;
  EXPECT_TRUE(FromProto(wire, 1, kTwoWords, out).ok());
}

// The task key is a content hash: the same for equal specs (core or wire form), different when
// any field changes, including text moving between fields.
TEST(ConvertTest, TaskKeyIsAStableContentHash) {
  const TaskSpec spec{"pddl", "(define (domain d))", "(define (problem p))", ""};
  v1::TaskSpec wire;
  ToProto(spec, &wire);
  EXPECT_EQ(TaskKey(spec).size(), 32u);
  EXPECT_EQ(TaskKey(spec), TaskKey(wire));
  EXPECT_EQ(TaskKey(spec), TaskKey(TaskSpec(spec)));
  TaskSpec other = spec;
  other.options_json = "{}";
  EXPECT_NE(TaskKey(other), TaskKey(spec));
  EXPECT_NE(TaskKey(TaskSpec{"pddl", "ab", "c", ""}), TaskKey(TaskSpec{"pddl", "a", "bc", ""}));
  // SHA-256 of the length-prefixed fields: fixed across processes and builds.
  EXPECT_EQ(TaskKey(TaskSpec{"", "", "", ""}).substr(0, 4), std::string("\x66\x68\x7a\xad", 4));
}

TEST(ConvertTest, OutcomesMirrorSearchOutcome) {
  for (SearchOutcome o :
       {SearchOutcome::kSolved, SearchOutcome::kUnsolvable, SearchOutcome::kBudgetExhausted,
        SearchOutcome::kTimeLimit, SearchOutcome::kCancelled, SearchOutcome::kIncomplete}) {
    v1::Outcome wire = ToProto(o);
    EXPECT_NE(wire, v1::OUTCOME_UNSPECIFIED);
    absl::StatusOr<SearchOutcome> back = FromProto(wire);
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(*back, o);
  }
  EXPECT_EQ(OutcomeName(v1::OUTCOME_BUDGET_EXHAUSTED), "BUDGET_EXHAUSTED");
  EXPECT_EQ(OutcomeName(v1::OUTCOME_SOLVED), "SOLVED");
  EXPECT_FALSE(FromProto(v1::OUTCOME_UNSPECIFIED).ok());
}

TEST(ConvertTest, BudgetAndStatsRoundTrip) {
  Budget b;
  b.max_expansions = 10;
  b.max_generated = 20;
  b.max_successor_calls = 30;
  b.max_memory_bytes = 40;
  b.max_time = absl::Milliseconds(1500);
  v1::Budget wire;
  ToProto(b, &wire);
  EXPECT_DOUBLE_EQ(wire.max_seconds(), 1.5);
  Budget back = FromProto(wire);
  EXPECT_EQ(back.max_expansions, 10);
  EXPECT_EQ(back.max_memory_bytes, 40);
  EXPECT_EQ(back.max_time, absl::Milliseconds(1500));
  EXPECT_EQ(FromProto(v1::Budget()).max_time, absl::InfiniteDuration());

  SearchStats s;
  s.expanded = 1;
  s.generated = 2;
  s.duplicates = 3;
  s.pruned_by_novelty = 4;
  s.successor_calls = 5;
  s.stored_states = 6;
  s.peak_memory_bytes = 7;
  s.search_seconds = 0.5;
  v1::SearchStats wire_stats;
  ToProto(s, &wire_stats);
  SearchStats s2 = FromProto(wire_stats);
  EXPECT_EQ(s2.pruned_by_novelty, 4);
  EXPECT_EQ(s2.peak_memory_bytes, 7);
  EXPECT_DOUBLE_EQ(s2.search_seconds, 0.5);
}

TEST(ConvertTest, ObservationKeepsGroundTruth) {
  Observation o;
  o.image = std::string("\x89PNG\0\1", 6);
  o.mime_type = "image/png";
  o.truth = GroundTruth{{Object{"a", "block"}},
                        {Atom{"clear", {"a"}, false}},
                        {Atom{"on", {"a", "b"}, true}},
                        "put a on b"};
  v1::Observation wire;
  ToProto(o, &wire);
  Observation back = FromProto(wire);
  EXPECT_EQ(back.image, o.image);
  EXPECT_EQ(back.mime_type, "image/png");
  ASSERT_TRUE(back.truth.has_value());
  EXPECT_EQ(back.truth->objects, o.truth->objects);
  EXPECT_EQ(back.truth->goal, o.truth->goal);
  EXPECT_EQ(back.truth->goal_text, "put a on b");
  EXPECT_FALSE(FromProto(v1::Observation()).truth.has_value());
}

TEST(ConvertTest, PlanRequestRoundTrip) {
  PlanRequest r;
  r.world = "sprite-blocks";
  r.domain_pddl = "(define (domain d))";
  r.objects = {Object{"a", "block"}};
  r.init = {Atom{"clear", {"a"}, false}};
  r.goal_text = "a on b";
  r.engine = "bfs";
  r.engine_options = {{"width", "2"}};
  r.ground_observation = false;
  Budget budget;
  budget.max_expansions = 7;
  v1::PlanRequest wire;
  ToProto(r, budget, &wire);
  EXPECT_EQ(wire.start_case(), v1::PlanRequest::kSymbolic);
  EXPECT_EQ(wire.budget().max_expansions(), 7);
  absl::StatusOr<PlanRequest> back = FromProto(wire);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->world, r.world);
  EXPECT_EQ(back->objects, r.objects);
  EXPECT_EQ(back->init, r.init);
  EXPECT_EQ(back->goal_text, "a on b");
  EXPECT_EQ(back->engine_options, r.engine_options);
  EXPECT_FALSE(back->ground_observation);
}

TEST(ConvertTest, PlanRequestDefaultsAndMissingStart) {
  v1::PlanRequest wire;
  EXPECT_EQ(FromProto(wire).status().code(), absl::StatusCode::kInvalidArgument);
  wire.set_problem_pddl("(define (problem p))");
  absl::StatusOr<PlanRequest> r = FromProto(wire);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->world, "pddl");
  EXPECT_EQ(r->engine, kDefaultEngine);
  EXPECT_TRUE(r->ground_observation);  // absent means true
}

TEST(ConvertTest, PlanResultRoundTrip) {
  PlanResult r;
  r.outcome = SearchOutcome::kSolved;
  r.plan = {GroundAction{"pickup", {"a"}}, GroundAction{"stack", {"a", "b"}}};
  r.stats.expanded = 12;
  r.objects = {Object{"a", "block"}};
  r.init = {Atom{"clear", {"a"}, false}};
  r.goal = {Atom{"on", {"a", "b"}, false}};
  r.problem_pddl = "(define ...)";
  r.validated = true;
  r.grounding.vlm_calls = 2;
  r.total_seconds = 0.25;
  v1::PlanResponse wire;
  ToProto(r, &wire);
  absl::StatusOr<PlanResult> back = FromProto(wire);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->plan, r.plan);
  EXPECT_EQ(back->stats.expanded, 12);
  EXPECT_EQ(back->goal, r.goal);
  EXPECT_TRUE(back->validated);
  EXPECT_EQ(back->grounding.vlm_calls, 2);
  EXPECT_DOUBLE_EQ(back->total_seconds, 0.25);
}

}  // namespace
}  // namespace symbolizer::convert
