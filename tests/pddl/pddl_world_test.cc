// PddlTask semantics on small hand-written domains: PDDL effect semantics, equality and static
// folding, residual preconditions, Expand/Step contracts, Render, registry and examples.
#include "sim/pddl/pddl_world.h"

#include <string>
#include <thread>
#include <vector>

#include "absl/status/status.h"
#include "core/pddl/grounded_task.h"
#include "core/pddl/validate.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/pddl/test_util.h"

namespace symbolizer::sim {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::shared_ptr<const PddlTask> MustCompile(const std::string& domain, const std::string& problem,
                                            const std::string& options = "") {
  auto task = PddlTask::Compile(TaskSpec{"pddl", domain, problem, options});
  EXPECT_TRUE(task.ok()) << task.status();
  return task.ok() ? *task : nullptr;
}

constexpr char kSwitchDomain[] = R"(
(define (domain switches)
  (:requirements :strips :negative-preconditions :conditional-effects :equality)
  (:predicates (on ?x) (linked ?x ?y) (lit))
  (:action flip
    :parameters (?x)
    :effect (and (when (on ?x) (not (on ?x))) (when (not (on ?x)) (on ?x))))
  (:action refresh
    :parameters ()
    :precondition (lit)
    :effect (and (not (lit)) (lit)))
  (:action link
    :parameters (?x ?y)
    :precondition (and (linked ?x ?y) (not (= ?x ?y)) (or (on ?x) (on ?y)))
    :effect (lit)))
)";

constexpr char kSwitchProblem[] = R"(
(define (problem two) (:domain switches)
  (:objects s1 s2 s3)
  (:init (on s1) (linked s1 s2) (linked s2 s2) (linked s3 s1))
  (:goal (and (lit) (not (on s1)))))
)";

TEST(PddlWorldTest, ConditionalEffectsReadThePreStateAndDeletesPrecedeAdds) {
  auto task = MustCompile(kSwitchDomain, kSwitchProblem);
  ASSERT_NE(task, nullptr);
  const TaskInfo& info = task->info();
  ActionId flip1 = *info.FindAction(GroundAction{"flip", {"s1"}});
  auto off = task->Step(info.initial.view(), flip1);
  ASSERT_TRUE(off.ok() && off->has_value());
  EXPECT_FALSE((*off)->Has(*info.FindAtom(Atom{"on", {"s1"}})));
  auto on = task->Step((*off)->view(), flip1);
  ASSERT_TRUE(on.ok() && on->has_value());
  EXPECT_TRUE((*on)->Has(*info.FindAtom(Atom{"on", {"s1"}})));

  // (and (not (lit)) (lit)): lit stays true.
  ActionId link = *info.FindAction(GroundAction{"link", {"s1", "s2"}});
  auto lit = task->Step(info.initial.view(), link);
  ASSERT_TRUE(lit.ok() && lit->has_value());
  ActionId refresh = *info.FindAction(GroundAction{"refresh", {}});
  auto again = task->Step((*lit)->view(), refresh);
  ASSERT_TRUE(again.ok() && again->has_value());
  EXPECT_TRUE((*again)->Has(*info.FindAtom(Atom{"lit", {}})));
}

TEST(PddlWorldTest, EqualityAndStaticsPruneTheActionSpace) {
  auto task = MustCompile(kSwitchDomain, kSwitchProblem);
  ASSERT_NE(task, nullptr);
  const TaskInfo& info = task->info();
  // link needs static (linked ?x ?y) and ?x != ?y: only (s1 s2) and (s3 s1) survive.
  EXPECT_TRUE(info.FindAction(GroundAction{"link", {"s1", "s2"}}).has_value());
  EXPECT_TRUE(info.FindAction(GroundAction{"link", {"s3", "s1"}}).has_value());
  EXPECT_FALSE(info.FindAction(GroundAction{"link", {"s2", "s2"}}).has_value());
  EXPECT_FALSE(info.FindAction(GroundAction{"link", {"s1", "s3"}}).has_value());
  // Static atoms true in init are in the atom space and hold in the initial state.
  auto linked = info.FindAtom(Atom{"linked", {"s2", "s2"}});
  ASSERT_TRUE(linked.has_value());
  EXPECT_TRUE(info.initial.Has(*linked));
  // Static: the atoms no effect touches (linked), not those only conditional effects change (on)
  // nor one an action deletes and adds (lit).
  std::vector<std::string> statics;
  for (AtomId a : info.static_atoms) statics.push_back(info.atoms[a].ToString());
  EXPECT_THAT(statics, ElementsAre("(linked s1 s2)", "(linked s2 s2)", "(linked s3 s1)"));
  // Schema order, then argument order.
  std::vector<std::string> actions;
  for (const GroundAction& a : info.actions) actions.push_back(a.ToString());
  EXPECT_THAT(actions, ElementsAre("(flip s1)", "(flip s2)", "(flip s3)", "(refresh)",
                                   "(link s1 s2)", "(link s3 s1)"));
  // The disjunction survives grounding as a residual condition.
  const pddl::GroundedTask& g = task->grounded();
  EXPECT_TRUE(g.HasResidualPrecondition(*g.FindAction(GroundAction{"link", {"s3", "s1"}})));
  // The goal is literal; BFS finds flip s1 after a link.
  ASSERT_EQ(info.goal.size(), 2u);
  EXPECT_FALSE(info.goal[1].positive);
  auto plan = pddl::testing::Bfs(*task);
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(plan->size(), 2u);
}

TEST(PddlWorldTest, ResidualDisjunctionIsEvaluated) {
  auto task = MustCompile(kSwitchDomain, kSwitchProblem);
  ASSERT_NE(task, nullptr);
  const TaskInfo& info = task->info();
  ActionId link31 = *info.FindAction(GroundAction{"link", {"s3", "s1"}});
  EXPECT_TRUE(task->Applicable(info.initial.view(), link31));  // (on s1)
  ActionId flip1 = *info.FindAction(GroundAction{"flip", {"s1"}});
  auto off = task->Step(info.initial.view(), flip1);
  ASSERT_TRUE(off.ok() && off->has_value());
  EXPECT_FALSE(task->Applicable((*off)->view(), link31));  // neither s3 nor s1 on
  auto step = task->Step((*off)->view(), link31);
  ASSERT_TRUE(step.ok());
  EXPECT_FALSE(step->has_value());
}

TEST(PddlWorldTest, UnreachableGoalAtomsStillHaveIds) {
  auto task = MustCompile(kSwitchDomain, R"(
    (define (problem p) (:domain switches) (:objects a b)
      (:init (on a)) (:goal (and (linked a b) (on b)))))");
  ASSERT_NE(task, nullptr);
  EXPECT_TRUE(task->info().FindAtom(Atom{"linked", {"a", "b"}}).has_value());
  EXPECT_EQ(task->info().goal.size(), 2u);
  EXPECT_FALSE(pddl::testing::Bfs(*task).has_value());
}

TEST(PddlWorldTest, ExpandContract) {
  auto task = MustCompile(kSwitchDomain, kSwitchProblem);
  ASSERT_NE(task, nullptr);
  const TaskInfo& info = task->info();
  State s0 = info.initial;
  State s1 = **task->Step(s0.view(), *info.FindAction(GroundAction{"flip", {"s2"}}));
  std::vector<StateView> batch{s0.view(), s1.view(), s0.view()};
  ExpandResult out;
  ASSERT_TRUE(task->Expand(batch, out).ok());
  ASSERT_EQ(out.num_parents(), 3u);
  EXPECT_EQ(out.words_per_state, info.words_per_state());
  for (size_t p = 0; p < 3; ++p) {
    std::vector<ActionId> expected = task->ApplicableActions(batch[p]);
    std::vector<ActionId> got(out.action.begin() + out.begin[p],
                              out.action.begin() + out.begin[p + 1]);
    EXPECT_EQ(got, expected);
    for (uint32_t j = out.begin[p]; j < out.begin[p + 1]; ++j) {
      auto next = task->Step(batch[p], out.action[j]);
      ASSERT_TRUE(next.ok() && next->has_value());
      StateView v = out.successor(j);
      EXPECT_EQ(std::vector<uint64_t>(v.bits.begin(), v.bits.end()), (*next)->bits);
    }
  }
  EXPECT_TRUE(out.snapshots.empty());
  // Malformed inputs.
  std::vector<uint64_t> bad(info.words_per_state() + 1, 0);
  StateView bad_view{bad, {}};
  EXPECT_EQ(task->Expand({&bad_view, 1}, out).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(task->Step(bad_view, 0).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(task->Step(s0.view(), static_cast<ActionId>(info.actions.size())).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(PddlWorldTest, RenderIsDeterministicTextWithTruth) {
  auto task = MustCompile(kSwitchDomain, kSwitchProblem);
  ASSERT_NE(task, nullptr);
  auto obs = task->Render(task->info().initial.view(), RenderOptions{});
  ASSERT_TRUE(obs.ok()) << obs.status();
  EXPECT_TRUE(obs->mime_type.empty());
  EXPECT_FALSE(obs->has_image());
  EXPECT_EQ(obs->text,
            "Objects: s1, s2, s3 (object).\n"
            "Facts: (on s1), (linked s1 s2), (linked s2 s2), (linked s3 s1).\n"
            "Goal: (lit), (not (on s1)).\n");
  ASSERT_TRUE(obs->truth.has_value());
  EXPECT_EQ(obs->truth->atoms.size(), 4u);
  EXPECT_EQ(obs->truth->goal.size(), 2u);
  EXPECT_EQ(obs->truth->objects.size(), 3u);
}

TEST(PddlWorldTest, CompileErrorsCarryPositions) {
  auto no_domain = PddlTask::Compile(TaskSpec{"pddl", "", kSwitchProblem, ""});
  EXPECT_EQ(no_domain.status().code(), absl::StatusCode::kInvalidArgument);
  auto bad =
      PddlTask::Compile(TaskSpec{"pddl", kSwitchDomain,
                                 "(define (problem p)\n (:domain switches)\n (:goal (on x)))", ""},
                        "d.pddl", "p.pddl");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(bad.status().message()), HasSubstr("p.pddl:3:13: unknown object 'x'"));
  auto disjunctive_goal = PddlTask::Compile(TaskSpec{
      "pddl", kSwitchDomain,
      "(define (problem p) (:domain switches) (:objects a) (:goal (or (on a) (lit))))", ""});
  EXPECT_EQ(disjunctive_goal.status().code(), absl::StatusCode::kInvalidArgument);
  auto bad_options =
      PddlTask::Compile(TaskSpec{"pddl", kSwitchDomain, kSwitchProblem, "{\"x\":1}"});
  EXPECT_EQ(bad_options.status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(PddlWorldTest, AllAtomsOptionWidensTheAtomSpaceOnly) {
  auto narrow = MustCompile(kSwitchDomain, kSwitchProblem);
  auto wide = MustCompile(kSwitchDomain, kSwitchProblem, R"({"all_atoms": true})");
  ASSERT_NE(narrow, nullptr);
  ASSERT_NE(wide, nullptr);
  // on x3 and lit are reachable either way; with all atoms every (on ?x) and (lit) is there.
  EXPECT_GE(wide->info().atoms.size(), narrow->info().atoms.size());
  EXPECT_EQ(wide->info().actions, narrow->info().actions);
  auto plan = pddl::testing::Bfs(*wide);
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(plan->size(), 2u);
}

TEST(PddlWorldTest, ForallPreconditionsAndExistsGround) {
  constexpr char kDomain[] = R"(
  (define (domain rooms)
    (:requirements :typing :adl)
    (:types room key)
    (:predicates (at ?r - room) (door ?a - room ?b - room) (locked ?r - room) (has ?k - key)
                 (opens ?k - key ?r - room))
    (:action go :parameters (?a - room ?b - room)
      :precondition (and (at ?a) (door ?a ?b)
                         (imply (locked ?b) (exists (?k - key) (and (has ?k) (opens ?k ?b)))))
      :effect (and (not (at ?a)) (at ?b)))
    (:action take :parameters (?k - key)
      :precondition (forall (?r - room) (not (locked ?r)))
      :effect (has ?k))
    (:action unlock-all :parameters ()
      :precondition (exists (?k - key) (has ?k))
      :effect (forall (?r - room) (not (locked ?r)))))
  )";
  // Without a key, take is blocked by the locked room (forall) and unlock-all needs a key
  // (exists): r3 stays out of reach.
  auto locked = MustCompile(kDomain, R"(
  (define (problem p) (:domain rooms)
    (:objects r1 r2 r3 - room k1 - key)
    (:init (at r1) (door r1 r2) (door r2 r3) (locked r3) (opens k1 r3))
    (:goal (at r3))))");
  ASSERT_NE(locked, nullptr);
  EXPECT_FALSE(pddl::testing::Bfs(*locked).has_value());
  // With the key, the imply/exists condition lets go r2 r3 through.
  auto keyed = MustCompile(kDomain, R"(
  (define (problem p) (:domain rooms)
    (:objects r1 r2 r3 - room k1 - key)
    (:init (at r1) (door r1 r2) (door r2 r3) (locked r3) (opens k1 r3) (has k1))
    (:goal (at r3))))");
  ASSERT_NE(keyed, nullptr);
  auto plan = pddl::testing::Bfs(*keyed);
  ASSERT_TRUE(plan.has_value());
  std::vector<std::string> steps;
  for (ActionId a : *plan) steps.push_back(keyed->info().actions[a].ToString());
  EXPECT_THAT(steps, ElementsAre("(go r1 r2)", "(go r2 r3)"));
  // take's forall over rooms is false in init (r3 locked) but unlock-all makes it true.
  ActionId take = *keyed->info().FindAction(GroundAction{"take", {"k1"}});
  EXPECT_FALSE(keyed->Applicable(keyed->info().initial.view(), take));
  ActionId unlock = *keyed->info().FindAction(GroundAction{"unlock-all", {}});
  auto unlocked = keyed->Step(keyed->info().initial.view(), unlock);
  ASSERT_TRUE(unlocked.ok() && unlocked->has_value());
  EXPECT_TRUE(keyed->Applicable((*unlocked)->view(), take));
}

TEST(PddlWorldTest, ValidatorMessages) {
  auto task = PddlTask::Compile(PddlWorldExamples()[0]);  // 4 blocks: a on b on c, d
  ASSERT_TRUE(task.ok()) << task.status();
  const pddl::Domain& d = (*task)->domain();
  const pddl::Problem& p = (*task)->problem();
  auto check = [&](std::vector<GroundAction> plan, absl::StatusCode code, const std::string& msg) {
    absl::Status s = pddl::ValidatePlan(d, p, plan);
    EXPECT_EQ(s.code(), code) << s;
    EXPECT_EQ(std::string(s.message()), msg);
  };
  check({{"stack", {"a", "b"}}}, absl::StatusCode::kFailedPrecondition,
        "step 1 of 1 (stack a b): unmet precondition (holding a), (clear b)");
  check({{"unstack", {"a", "b"}}, {"stack", {"a", "d"}}, {"unstack", {"b", "a"}}},
        absl::StatusCode::kFailedPrecondition,
        "step 3 of 3 (unstack b a): unmet precondition (on b a)");
  check({{"pick-up", {"z"}}}, absl::StatusCode::kInvalidArgument,
        "step 1 of 1 (pick-up z): unknown object 'z'");
  check({{"fly", {"a"}}}, absl::StatusCode::kInvalidArgument,
        "step 1 of 1 (fly a): unknown action 'fly'");
  check({{"stack", {"a"}}}, absl::StatusCode::kInvalidArgument,
        "step 1 of 1 (stack a): action 'stack' takes 2 arguments, got 1");
  check({}, absl::StatusCode::kFailedPrecondition,
        "after 0 steps the goal does not hold: unmet (on d c), (on c b), (on b a)");
  check({{"unstack", {"a", "b"}}, {"put-down", {"a"}}}, absl::StatusCode::kFailedPrecondition,
        "after 2 steps the goal does not hold: unmet (on d c), (on c b), (on b a)");
}

TEST(PddlWorldTest, DeterministicAndThreadSafe) {
  std::vector<TaskSpec> examples = PddlWorldExamples();
  for (const TaskSpec& spec : examples) {
    auto a = PddlTask::Compile(spec);
    auto b = PddlTask::Compile(spec);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ((*a)->info().atoms, (*b)->info().atoms);
    EXPECT_EQ((*a)->info().actions, (*b)->info().actions);
    EXPECT_EQ((*a)->info().initial, (*b)->info().initial);
    // A breadth-first layer of states, expanded by 4 threads at once, gives identical bytes.
    const PddlTask& task = **a;
    std::vector<State> states{task.info().initial};
    for (size_t i = 0; i < states.size() && states.size() < 200; ++i) {
      for (ActionId act : task.ApplicableActions(states[i].view())) {
        states.push_back(**task.Step(states[i].view(), act));
      }
    }
    std::vector<StateView> views;
    for (const State& st : states) views.push_back(st.view());
    ExpandResult reference;
    ASSERT_TRUE(task.Expand(views, reference).ok());
    std::vector<ExpandResult> results(4);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&, t] {
        for (int rep = 0; rep < 20; ++rep) {
          if (!task.Expand(views, results[t]).ok()) return;
        }
      });
    }
    for (std::thread& th : threads) th.join();
    for (const ExpandResult& r : results) {
      EXPECT_EQ(r.begin, reference.begin);
      EXPECT_EQ(r.action, reference.action);
      EXPECT_EQ(r.bits, reference.bits);
    }
  }
}

TEST(PddlWorldTest, RegistryExamplesCompileAndSolve) {
  WorldRegistry registry;
  RegisterPddlWorlds(registry);
  auto world = registry.Find("pddl");
  ASSERT_TRUE(world.ok()) << world.status();
  ASSERT_EQ(registry.List().size(), 1u);
  std::vector<TaskSpec> examples = registry.List()[0]->examples();
  ASSERT_GE(examples.size(), 2u);
  for (const TaskSpec& spec : examples) {
    EXPECT_EQ(spec.world, "pddl");
    auto compiled = (*world)->Compile(spec);
    ASSERT_TRUE(compiled.ok()) << compiled.status();
    auto task = PddlTask::Compile(spec);
    ASSERT_TRUE(task.ok());
    auto plan = pddl::testing::Bfs(**task);
    ASSERT_TRUE(plan.has_value()) << spec.problem_pddl;
    std::vector<GroundAction> steps;
    for (ActionId a : *plan) steps.push_back((*task)->info().actions[a]);
    EXPECT_TRUE(pddl::ValidatePlan((*task)->domain(), (*task)->problem(), steps).ok());
  }
}

}  // namespace
}  // namespace symbolizer::sim
