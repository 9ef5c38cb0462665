// The planning pipeline end to end, in process: the real PDDL world behind sim::Simulator, the
// oracle (and noisy) grounder, and the default search engine, on the PDDLGym and ProDG data.
// Every path of PlanRequest (scene + observation, scene as given, client observation, symbolic
// state; goal literals, goal text, the problem's goal) and the error codes.
#include "core/planner/planner.h"

#include <string>
#include <vector>

#include "core/grounding/oracle_grounder.h"
#include "core/pddl/pddl.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/simulator.h"
#include "tests/testing/test_files.h"

namespace symbolizer {
namespace {

using ::testing::HasSubstr;

std::string DataPath(const std::string& rel) {
  return std::string(SYMBOLIZER_SHARED_DIR) + "/data/" + rel;
}

struct Case {
  std::string domain;       // relative to data/
  std::string problem;      // relative to data/
  std::string instruction;  // relative to data/, may be empty
};

std::vector<Case> DataCases() {
  std::vector<Case> cases;
  for (int i : {1, 3, 5, 7, 9}) {
    cases.push_back(
        {"pddlgym/blocks.pddl", "pddlgym/blocks/problem" + std::to_string(i) + ".pddl", ""});
    cases.push_back({"pddlgym/blocks_operator_actions.pddl",
                     "pddlgym/blocks_operator_actions/problem" + std::to_string(i) + ".pddl", ""});
  }
  for (int i = 0; i < 4; ++i) {
    cases.push_back(
        {"pddlgym/hanoi.pddl", "pddlgym/hanoi/problem" + std::to_string(i) + ".pddl", ""});
  }
  for (int i = 0; i < 6; ++i) {
    cases.push_back({"pddlgym/hanoi_operator_actions.pddl",
                     "pddlgym/hanoi_operator_actions/problem" + std::to_string(i) + ".pddl", ""});
  }
  for (const char* d : {"blocksworld", "hanoi", "cooking"}) {
    for (int i = 1; i <= 7; ++i) {
      const std::string n = std::to_string(i);
      cases.push_back({std::string("prodg/") + d + "/domain.pddl",
                       std::string("prodg/") + d + "/problems/problem" + n + ".pddl",
                       std::string("prodg/") + d + "/instructions/problem" + n + ".txt"});
    }
  }
  return cases;
}

SearchControl Control() {
  SearchControl control;
  control.budget.max_time = absl::Seconds(120);
  control.deadline = Deadline::In(absl::Seconds(180));
  return control;
}

class PlannerTest : public ::testing::Test {
 protected:
  PlannerTest() : simulator_(registry_), planner_(simulator_, oracle_) {}
  static void SetUpTestSuite() {}
  void SetUp() override { sim::RegisterBuiltinWorlds(registry_); }

  PlanRequest Request(const Case& c) {
    PlanRequest request;
    request.world = "pddl";
    request.domain_pddl = ReadTestFile(DataPath(c.domain));
    request.problem_pddl = ReadTestFile(DataPath(c.problem));
    return request;
  }

  // The parsed problem, for comparing what the pipeline grounded with the file.
  pddl::Problem Parsed(const PlanRequest& request) {
    auto domain = pddl::ParseDomain(request.domain_pddl);
    EXPECT_TRUE(domain.ok()) << domain.status();
    auto problem = pddl::ParseProblem(request.problem_pddl, *domain);
    EXPECT_TRUE(problem.ok()) << problem.status();
    return *problem;
  }

  sim::WorldRegistry registry_;
  sim::Simulator simulator_;
  OracleGrounder oracle_;
  Planner planner_;
};

std::vector<Atom> Sorted(std::vector<Atom> atoms) {
  std::sort(atoms.begin(), atoms.end());
  return atoms;
}

std::vector<Atom> Positive(const std::vector<Atom>& atoms) {
  std::vector<Atom> out;
  for (const Atom& a : atoms) {
    if (!a.negated) out.push_back(a);
  }
  return out;
}

TEST_F(PlannerTest, SolvesAndValidatesEveryDataProblemFromItsObservation) {
  for (const Case& c : DataCases()) {
    SCOPED_TRACE(c.problem);
    PlanRequest request = Request(c);
    absl::StatusOr<PlanResult> result = planner_.Plan(request, Control());
    ASSERT_TRUE(result.ok()) << result.status();
    EXPECT_EQ(result->outcome, SearchOutcome::kSolved) << SearchOutcomeName(result->outcome);
    EXPECT_TRUE(result->validated);
    EXPECT_FALSE(result->plan.empty());
    EXPECT_GT(result->stats.expanded, 0);
    EXPECT_GT(result->total_seconds, 0);
    // The oracle grounded exactly the scene, and the goal is the problem's.
    pddl::Problem parsed = Parsed(request);
    std::optional<std::vector<Atom>> goal = parsed.GoalLiterals();
    ASSERT_TRUE(goal.has_value());
    EXPECT_EQ(Sorted(result->goal), Sorted(*goal));
    EXPECT_EQ(Sorted(Positive(result->init)), Sorted(parsed.init));
    EXPECT_THAT(result->problem_pddl, HasSubstr("(:goal"));
  }
}

TEST_F(PlannerTest, SymbolicSceneIsPlannedAsGiven) {
  for (const Case& c : {DataCases()[0], DataCases()[10], DataCases()[30]}) {
    SCOPED_TRACE(c.problem);
    PlanRequest request = Request(c);
    request.ground_observation = false;
    auto result = planner_.Plan(request, Control());
    ASSERT_TRUE(result.ok()) << result.status();
    EXPECT_EQ(result->outcome, SearchOutcome::kSolved);
    EXPECT_TRUE(result->validated);
    pddl::Problem parsed = Parsed(request);
    EXPECT_EQ(Sorted(result->init), Sorted(parsed.init));
  }
}

TEST_F(PlannerTest, ObjectsAndInitWithGoalLiterals) {
  PlanRequest request = Request({"pddlgym/blocks_operator_actions.pddl",
                                 "pddlgym/blocks_operator_actions/problem1.pddl", ""});
  pddl::Problem parsed = Parsed(request);
  request.problem_pddl.clear();
  request.objects = parsed.objects;
  request.init = parsed.init;
  // Not the file's goal: a, b, c, d stacked the other way round from the file's goal.
  request.goal = {Atom{"on", {"a", "b"}}, Atom{"on", {"b", "c"}}, Atom{"on", {"c", "d"}},
                  Atom{"clear", {"a"}, false}};
  auto result = planner_.Plan(request, Control());
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->outcome, SearchOutcome::kSolved);
  EXPECT_TRUE(result->validated);
  EXPECT_EQ(result->goal, request.goal);
}

TEST_F(PlannerTest, ClientObservationWithGoalTextUsesTheOracleTruth) {
  const Case c{"prodg/blocksworld/domain.pddl", "prodg/blocksworld/problems/problem3.pddl",
               "prodg/blocksworld/instructions/problem3.txt"};
  PlanRequest scene = Request(c);
  // The client's observation: what the simulator renders for the scene (truth attached).
  TaskSpec spec{"pddl", scene.domain_pddl, scene.problem_pddl, ""};
  auto reset = simulator_.Reset(spec, true, Deadline::Infinite());
  ASSERT_TRUE(reset.ok()) << reset.status();
  ASSERT_TRUE(reset->observation.has_value());

  PlanRequest request;
  request.world = "pddl";
  request.domain_pddl = scene.domain_pddl;
  request.observation = reset->observation;
  request.goal_text = ReadTestFile(DataPath(c.instruction));
  ASSERT_FALSE(request.goal_text.empty());
  // The truth says which instruction its goal means (as the evaluation harness attaches it).
  request.observation->truth->goal_text = request.goal_text;
  auto result = planner_.Plan(request, Control());
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->outcome, SearchOutcome::kSolved);
  EXPECT_TRUE(result->validated);
  EXPECT_EQ(Sorted(result->goal), Sorted(reset->info.GoalAtoms()));

  // Without goal text or literals an observation has no goal.
  request.goal_text.clear();
  EXPECT_EQ(planner_.Plan(request, Control()).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST_F(PlannerTest, SceneWithGoalTextTheOracleCannotReadIsInvalid) {
  // A rendered scene's truth knows its own goal, not what some text means: the oracle refuses the
  // text rather than plan the scene's goal in its place.
  const Case c{"prodg/hanoi/domain.pddl", "prodg/hanoi/problems/problem2.pddl",
               "prodg/hanoi/instructions/problem2.txt"};
  PlanRequest request = Request(c);
  request.goal_text = ReadTestFile(DataPath(c.instruction));
  auto result = planner_.Plan(request, Control());
  EXPECT_EQ(result.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(result.status().message().find("vlm backend"), absl::string_view::npos);
}

TEST_F(PlannerTest, NoisyGroundingIsDeterministic) {
  OracleGrounder noisy(NoiseConfig{0.2, 0.2, 11});
  Planner planner(simulator_, noisy);
  PlanRequest request =
      Request({"prodg/blocksworld/domain.pddl", "prodg/blocksworld/problems/problem5.pddl", ""});
  auto first = planner.Plan(request, Control());
  auto second = planner.Plan(request, Control());
  ASSERT_TRUE(first.ok()) << first.status();
  ASSERT_TRUE(second.ok()) << second.status();
  EXPECT_EQ(first->problem_pddl, second->problem_pddl);
  EXPECT_EQ(first->init, second->init);
  EXPECT_EQ(first->outcome, second->outcome);
  EXPECT_EQ(first->plan, second->plan);
  // The noise really changed the grounded scene.
  EXPECT_NE(Sorted(first->init), Sorted(Parsed(request).init));
}

TEST_F(PlannerTest, UnreachableGoalIsAnOutcomeNotAnError) {
  PlanRequest request = Request({"pddlgym/blocks_operator_actions.pddl",
                                 "pddlgym/blocks_operator_actions/problem1.pddl", ""});
  request.goal = {Atom{"on", {"a", "a"}}};
  auto result = planner_.Plan(request, Control());
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_NE(result->outcome, SearchOutcome::kSolved);
  EXPECT_FALSE(result->validated);
  EXPECT_TRUE(result->plan.empty());
}

// A simulator whose Step refuses every action: a plan found through Expand cannot be replayed.
class NoStepSimulator : public SimulatorPort {
 public:
  explicit NoStepSimulator(SimulatorPort& inner) : inner_(inner) {}
  absl::StatusOr<ResetResult> Reset(const TaskSpec& s, bool r, const CallContext& d) override {
    return inner_.Reset(s, r, d);
  }
  absl::StatusOr<std::unique_ptr<SuccessorGenerator>> Successors(
      const TaskSpec& s, const CallContext& d, const CancellationFlag* c) override {
    return inner_.Successors(s, d, c);
  }
  absl::StatusOr<std::optional<State>> Step(const TaskSpec&, const State&, ActionId,
                                            const CallContext&) override {
    return std::optional<State>();
  }
  absl::StatusOr<Observation> Render(const TaskSpec& s, const State& st,
                                     const CallContext& d) override {
    return inner_.Render(s, st, d);
  }
  absl::StatusOr<std::string> BuiltinDomain(const std::string& w, const CallContext& d) override {
    return inner_.BuiltinDomain(w, d);
  }

 private:
  SimulatorPort& inner_;
};

TEST_F(PlannerTest, PlanThatDoesNotReplayIsNotValidated) {
  NoStepSimulator broken(simulator_);
  Planner planner(broken, oracle_);
  auto result = planner.Plan(Request(DataCases()[1]), Control());
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->outcome, SearchOutcome::kSolved);
  EXPECT_FALSE(result->plan.empty());
  EXPECT_FALSE(result->validated);
}

TEST_F(PlannerTest, CancelledPlanStops) {
  // ProDG hanoi 7 has nine disks (a 511-step plan): not solved before the first Expand.
  PlanRequest request =
      Request({"prodg/hanoi/domain.pddl", "prodg/hanoi/problems/problem7.pddl", ""});
  CancellationFlag cancel;
  cancel.Cancel();
  SearchControl control = Control();
  control.cancel = &cancel;
  auto result = planner_.Plan(request, control);
  if (result.ok()) {
    EXPECT_EQ(result->outcome, SearchOutcome::kCancelled) << SearchOutcomeName(result->outcome);
    EXPECT_FALSE(result->validated);
  } else {
    EXPECT_EQ(result.status().code(), absl::StatusCode::kCancelled) << result.status();
  }
}

TEST_F(PlannerTest, ErrorCodes) {
  const Case c = DataCases()[1];
  {
    PlanRequest request = Request(c);
    request.world = "no-such-world";
    EXPECT_EQ(planner_.Plan(request, Control()).status().code(), absl::StatusCode::kNotFound);
  }
  {
    PlanRequest request = Request(c);
    request.domain_pddl = "(define (domain broken) (:predicates (on ?x ?y)";
    EXPECT_EQ(planner_.Plan(request, Control()).status().code(),
              absl::StatusCode::kInvalidArgument);
  }
  {
    PlanRequest request = Request(c);
    request.problem_pddl =
        "(define (problem p) (:domain blocks) (:objects a - block) (:init (on a)";
    EXPECT_EQ(planner_.Plan(request, Control()).status().code(),
              absl::StatusCode::kInvalidArgument);
  }
  {
    PlanRequest request = Request(c);
    request.problem_pddl.clear();
    Observation image;
    image.image = "\x89PNG\r\n";
    image.mime_type = "image/png";
    request.observation = image;
    request.goal = {Atom{"on", {"a", "b"}}};
    auto status = planner_.Plan(request, Control()).status();
    EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition) << status;
  }
  {
    PlanRequest request = Request(c);
    request.engine = "no-such-engine";
    EXPECT_EQ(planner_.Plan(request, Control()).status().code(),
              absl::StatusCode::kInvalidArgument);
  }
  {
    PlanRequest request = Request(c);
    request.goal = {Atom{"levitating", {"a"}}};
    EXPECT_EQ(planner_.Plan(request, Control()).status().code(),
              absl::StatusCode::kInvalidArgument);
  }
  {
    PlanRequest request = Request(c);
    request.ground_observation = false;
    request.problem_pddl.clear();
    request.objects = {Object{"a", "block"}};
    request.init = {Atom{"ontable", {"zz"}}};  // unknown object
    request.goal = {Atom{"ontable", {"a"}}};
    EXPECT_EQ(planner_.Plan(request, Control()).status().code(),
              absl::StatusCode::kInvalidArgument);
  }
  {
    PlanRequest request = Request(c);
    request.problem_pddl.clear();
    request.objects = {Object{"Block A", "block"}};  // not a PDDL name
    request.init = {};
    request.goal = {Atom{"ontable", {"Block A"}}};
    EXPECT_EQ(planner_.Plan(request, Control()).status().code(),
              absl::StatusCode::kInvalidArgument);
  }
  {
    PlanRequest request = Request(c);
    request.objects = {Object{"a", "block"}};  // two starts
    EXPECT_EQ(planner_.Plan(request, Control()).status().code(),
              absl::StatusCode::kInvalidArgument);
  }
  {
    PlanRequest request = Request(c);
    SearchControl control = Control();
    control.deadline = Deadline::In(absl::ZeroDuration());
    auto status = planner_.Plan(request, control).status();
    EXPECT_EQ(status.code(), absl::StatusCode::kDeadlineExceeded) << status;
  }
}

}  // namespace
}  // namespace symbolizer
