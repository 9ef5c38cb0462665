// The ExecutionService through its public RPC on loopback: real simulator and
// grounding servers (EmbeddedServices), the execution service hosted by the
// planner's server and, where a test needs other limits, by a server of its own
// over the same upstreams. The controller's "true world" is a separate
// in-process simulator task: the test steps it, renders what the robot would
// see, and reports that observation (or measured atoms) back.
#include "server/execution/execution_service.h"

#include <chrono>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/channel.h"
#include "client/remote_grounder.h"
#include "client/remote_simulator.h"
#include "core/execution/replay.h"
#include "core/pddl/pddl.h"
#include "gmock/gmock.h"
#include "grpcpp/generic/generic_stub.h"
#include "gtest/gtest.h"
#include "proto/convert/convert.h"
#include "server/common/metrics.h"
#include "server/embedded/embedded_services.h"
#include "sim/bullet/bullet_worlds.h"
#include "sim/simulator.h"
#include "symbolizer/v1/execution.grpc.pb.h"
#include "symbolizer/v1/grounding.grpc.pb.h"
#include "symbolizer/v1/planner.grpc.pb.h"
#include "tests/testing/embedded.h"
#include "tests/testing/metrics.h"
#include "tests/testing/test_files.h"

namespace symbolizer {
namespace {

using ::testing::HasSubstr;

using Stream = grpc::ClientReaderWriter<v1::ExecuteRequest, v1::ExecuteResponse>;

const std::string kBlocksDomain = ReadTestFile(SharedDataPath("pddlgym/blocks.pddl"));

// Blocks a, b, e on the table; the goal (on a b) never touches e.
const char kSmallProblem[] = R"((define (problem small) (:domain blocks)
  (:objects a b e - block robot - robot)
  (:init (clear a) (clear b) (clear e) (ontable a) (ontable b) (ontable e) (handempty robot)
    (pickup a) (putdown a) (unstack a) (stack a b) (stack a e)
    (pickup b) (putdown b) (unstack b) (stack b a) (stack b e)
    (pickup e) (putdown e) (unstack e) (stack e a) (stack e b))
  (:goal (and (on a b))))
)";

v1::ExecuteRequest Start(const TaskSpec& spec, v1::AtomScope compare = v1::ATOM_SCOPE_RELEVANT) {
  v1::ExecuteRequest request;
  v1::PlanRequest* plan = request.mutable_start()->mutable_plan();
  plan->set_world(spec.world);
  plan->set_domain_pddl(spec.domain_pddl);
  plan->set_problem_pddl(spec.problem_pddl);
  plan->set_world_options_json(spec.options_json);
  plan->mutable_budget()->set_max_seconds(60);
  request.mutable_start()->mutable_monitor()->set_compare(compare);
  return request;
}

v1::ExecuteRequest ReportAtoms(uint32_t step, const std::vector<Atom>& atoms) {
  v1::ExecuteRequest request;
  request.mutable_report()->set_step(step);
  convert::ToProtoList(atoms, request.mutable_report()->mutable_symbolic()->mutable_atoms());
  return request;
}

std::vector<Atom> Without(std::vector<Atom> atoms, const Atom& gone) {
  std::erase(atoms, gone);
  return atoms;
}

Atom A(const std::string& text) { return *ParseAtom(text); }

// The robot's world: a task of its own in an in-process simulator, stepped by
// action name.
class TrueWorld {
 public:
  explicit TrueWorld(const TaskSpec& spec) : simulator_(Registry()), spec_(spec) {
    absl::StatusOr<ResetResult> reset = simulator_.Reset(spec_, false, Deadline::Infinite());
    EXPECT_TRUE(reset.ok()) << reset.status();
    info_ = reset->info;
    state_ = info_.initial;
  }
  // Executes the action (no effect when `slip`).
  void Execute(const v1::Action& wire, bool slip = false) {
    std::optional<ActionId> id = info_.FindAction(convert::FromProto(wire));
    ASSERT_TRUE(id.has_value());
    if (slip) return;
    absl::StatusOr<std::optional<State>> next =
        simulator_.Step(spec_, state_, *id, Deadline::Infinite());
    ASSERT_TRUE(next.ok()) << next.status();
    ASSERT_TRUE(next->has_value()) << "the server asked for an inapplicable action";
    state_ = **next;
  }
  // Replaces the world by another scene of the same objects (a block knocked
  // off, say).
  void Become(const TaskSpec& spec) {
    spec_ = spec;
    absl::StatusOr<ResetResult> reset = simulator_.Reset(spec_, false, Deadline::Infinite());
    ASSERT_TRUE(reset.ok()) << reset.status();
    info_ = reset->info;
    state_ = info_.initial;
  }
  v1::ExecuteRequest Report(uint32_t step) {
    absl::StatusOr<Observation> seen = simulator_.Render(spec_, state_, Deadline::Infinite());
    EXPECT_TRUE(seen.ok()) << seen.status();
    v1::ExecuteRequest request;
    request.mutable_report()->set_step(step);
    convert::ToProto(*seen, request.mutable_report()->mutable_observation());
    return request;
  }
  bool GoalHolds() const { return info_.IsGoal(state_.view()); }

 private:
  static sim::WorldRegistry& Registry() {
    static sim::WorldRegistry* registry = [] {
      auto* r = new sim::WorldRegistry;
      sim::RegisterBuiltinWorlds(*r);
      return r;
    }();
    return *registry;
  }
  sim::Simulator simulator_;
  TaskSpec spec_;
  TaskInfo info_;
  State state_;
};

// What a session did, seen from the controller.
struct SessionRun {
  std::vector<v1::ExecuteResponse> responses;
  grpc::Status status;
  const v1::ExecuteResponse& last() const { return responses.back(); }
  int replanned_steps() const {
    int n = 0;
    for (const auto& r : responses) n += r.replanned();
    return n;
  }
};

// Runs a session to its end; `disturb(step, world)` acts after each action.
SessionRun Execute(v1::ExecutionService::Stub& stub, const v1::ExecuteRequest& start,
                   TrueWorld& world,
                   const std::function<void(uint32_t, const v1::Action&, TrueWorld&)>& act) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  std::unique_ptr<Stream> stream = stub.Execute(&context);
  SessionRun run;
  EXPECT_TRUE(stream->Write(start));
  v1::ExecuteResponse response;
  while (stream->Read(&response)) {
    run.responses.push_back(response);
    if (response.status() != v1::SESSION_STATUS_RUNNING || run.responses.size() > 60) break;
    act(response.step(), response.next_action(), world);
    EXPECT_TRUE(stream->Write(world.Report(response.step())));
  }
  stream->WritesDone();
  run.status = stream->Finish();
  return run;
}

// A session opened with `start`; `first` is the server's first response.
struct OpenSession {
  OpenSession(v1::ExecutionService::Stub& stub, const v1::ExecuteRequest& start)
      : stream(stub.Execute(&context)) {
    EXPECT_TRUE(stream->Write(start));
    EXPECT_TRUE(stream->Read(&first));
  }
  // Sends `request` and reads the answer into `response`.
  bool Exchange(const v1::ExecuteRequest& request, v1::ExecuteResponse& response) {
    return stream->Write(request) && stream->Read(&response);
  }
  grpc::ClientContext context;
  std::unique_ptr<Stream> stream;
  v1::ExecuteResponse first;
};

void Faithfully(uint32_t, const v1::Action& action, TrueWorld& world) { world.Execute(action); }

// An execution service of the test's own (other limits), over the embedded
// upstreams.
class OwnExecutionServer {
 public:
  OwnExecutionServer(const server::EmbeddedServices& upstream,
                     server::ExecutionServiceOptions options) {
    simulator_ = *client::RemoteSimulator::Connect({upstream.simulator_address()});
    grounder_ =
        std::make_unique<client::RemoteGrounder>(client::MakeChannel(upstream.grounder_address()));
    runner_ = std::make_unique<server::ServerRunner>(server::ServerOptions());
    service_ = std::make_unique<server::ExecutionServiceImpl>(*simulator_, *grounder_,
                                                              runner_->metrics(), options);
    runner_->AddService(service_.get(), server::kExecutionServiceName);
    EXPECT_TRUE(runner_->Start().ok());
    stub_ = v1::ExecutionService::NewStub(client::MakeChannel(runner_->address()));
  }
  ~OwnExecutionServer() { runner_->Shutdown(); }
  v1::ExecutionService::Stub& stub() { return *stub_; }
  server::ExecutionServiceImpl& service() { return *service_; }
  const server::Metrics& metrics() const { return runner_->metrics(); }
  // Waits until no session is open (sessions end asynchronously after the
  // call).
  bool Drained() {
    for (int i = 0; i < 200; ++i) {
      if (service_->active_sessions() == 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

 private:
  std::unique_ptr<client::RemoteSimulator> simulator_;
  std::unique_ptr<client::RemoteGrounder> grounder_;
  std::unique_ptr<server::ServerRunner> runner_;
  std::unique_ptr<server::ExecutionServiceImpl> service_;
  std::unique_ptr<v1::ExecutionService::Stub> stub_;
};

class ExecutionServiceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    services_ = testing::StartEmbedded().release();
    ASSERT_NE(services_, nullptr);
  }
  static void TearDownTestSuite() { delete services_; }

  // The service as deployed: hosted by the planner's server.
  std::unique_ptr<v1::ExecutionService::Stub> PlannerStub() {
    return v1::ExecutionService::NewStub(client::MakeChannel(services_->planner_address()));
  }
  static TaskSpec Blocks(const std::string& problem) {
    return TaskSpec{"pddl", kBlocksDomain,
                    ReadTestFile(SharedDataPath("pddlgym/blocks/" + problem)), ""};
  }

  static server::EmbeddedServices* services_;
};
server::EmbeddedServices* ExecutionServiceTest::services_ = nullptr;

TEST_F(ExecutionServiceTest, ReachesTheGoalWithoutDisturbance) {
  const TaskSpec spec = Blocks("problem1.pddl");
  TrueWorld world(spec);
  SessionRun run = Execute(*PlannerStub(), Start(spec, v1::ATOM_SCOPE_ALL), world, Faithfully);
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_FALSE(run.responses.empty());
  const v1::ExecuteResponse& first = run.responses.front();
  EXPECT_EQ(first.initial().outcome(), v1::OUTCOME_SOLVED);
  ASSERT_GT(first.plan().actions_size(), 0);
  EXPECT_EQ(first.predicted_size(), first.plan().actions_size());
  // The prediction travels once, in `predicted`, not again in the plan response.
  EXPECT_EQ(first.initial().trajectory_size(), 0);
  EXPECT_EQ(run.last().status(), v1::SESSION_STATUS_GOAL_REACHED) << run.last().reason();
  EXPECT_EQ(run.responses.size(), first.plan().actions_size() + 1u);
  for (const auto& r : run.responses) {
    EXPECT_EQ(r.divergence().missing_size() + r.divergence().unexpected_size(), 0);
  }
  EXPECT_EQ(run.replanned_steps(), 0);
  EXPECT_TRUE(world.GoalHolds());
}

TEST_F(ExecutionServiceTest, SlippedGraspForcesAReplan) {
  const TaskSpec spec = Blocks("problem1.pddl");
  TrueWorld world(spec);
  const double replans_before =
      testing::MetricValue(services_->metrics(), "symbolizer_execution_replans_total");
  const double divergences_before =
      testing::MetricValue(services_->metrics(), "symbolizer_execution_divergences_total");
  SessionRun run = Execute(*PlannerStub(), Start(spec), world,
                           [](uint32_t step, const v1::Action& action, TrueWorld& w) {
                             w.Execute(action, /*slip=*/step == 0);
                           });
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_GE(run.responses.size(), 2u);
  const v1::ExecuteResponse& after_slip = run.responses[1];
  EXPECT_GT(after_slip.divergence().missing_size(), 0);
  EXPECT_TRUE(after_slip.replanned());
  EXPECT_EQ(after_slip.replan().outcome(), v1::OUTCOME_SOLVED);
  EXPECT_FALSE(after_slip.replan().recompiled());  // the compiled task was reused
  EXPECT_GT(after_slip.plan().actions_size(), 0);
  EXPECT_EQ(run.last().status(), v1::SESSION_STATUS_GOAL_REACHED) << run.last().reason();
  EXPECT_EQ(run.last().replans(), 1);
  EXPECT_TRUE(world.GoalHolds());
  EXPECT_GE(testing::MetricValue(services_->metrics(), "symbolizer_execution_replans_total"),
            replans_before + 1);
  EXPECT_GE(testing::MetricValue(services_->metrics(), "symbolizer_execution_divergences_total"),
            divergences_before + 1);
}

TEST_F(ExecutionServiceTest, KnockedBlockInBulletBlocksIsReplannedAround) {
  // red on the table, blue on red, green on blue; the goal reverses the tower.
  const TaskSpec spec{"bullet-blocks", std::string(sim::bullet::BlocksDomain()),
                      sim::bullet::BlocksProblem(3, 1), "{\"width\": 96, \"height\": 96}"};
  TrueWorld world(spec);
  // After the first action (green lifted off blue), blue is knocked off red
  // onto the table.
  const TaskSpec knocked{spec.world, spec.domain_pddl,
                         R"((define (problem knocked)
    (:domain blocks) (:objects red blue green - block)
    (:init (ontable red) (ontable blue) (clear red) (clear blue) (holding green) (handfull))
    (:goal (and (on red blue) (on blue green)))))",
                         spec.options_json};
  SessionRun run = Execute(*PlannerStub(), Start(spec), world,
                           [&](uint32_t step, const v1::Action& action, TrueWorld& w) {
                             w.Execute(action);
                             if (step == 0) {
                               EXPECT_EQ(action.name(), "unstack");
                               w.Become(knocked);
                             }
                           });
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_GE(run.responses.size(), 2u);
  const v1::ExecuteResponse& after_knock = run.responses[1];
  std::set<std::string> missing;
  for (const v1::Atom& a : after_knock.divergence().missing()) {
    missing.insert(convert::FromProto(a).ToString());
  }
  EXPECT_TRUE(missing.count("(on blue red)")) << after_knock.DebugString();
  EXPECT_TRUE(after_knock.replanned());
  EXPECT_EQ(run.last().status(), v1::SESSION_STATUS_GOAL_REACHED) << run.last().reason();
  EXPECT_TRUE(world.GoalHolds());
}

TEST_F(ExecutionServiceTest, DivergenceOffThePlanDoesNotReplan) {
  const TaskSpec spec{"pddl", kBlocksDomain, kSmallProblem, ""};
  for (v1::AtomScope scope : {v1::ATOM_SCOPE_ALL, v1::ATOM_SCOPE_RELEVANT}) {
    OpenSession session(*PlannerStub(), Start(spec, scope));
    const v1::ExecuteResponse& first = session.first;
    ASSERT_EQ(first.plan().actions_size(), 2);  // pick-up a, stack a b
    // Exactly the prediction, except that e is reported no longer clear.
    std::vector<Atom> seen = convert::AtomsFromProto(first.predicted(0).atoms());
    v1::ExecuteResponse second;
    ASSERT_TRUE(session.Exchange(ReportAtoms(0, Without(seen, A("(clear e)"))), second));
    EXPECT_EQ(second.status(), v1::SESSION_STATUS_RUNNING);
    EXPECT_FALSE(second.replanned());
    EXPECT_EQ(second.replans(), 0);
    EXPECT_EQ(second.next_action().name(), first.plan().actions(1).name());
    if (scope == v1::ATOM_SCOPE_ALL) {
      ASSERT_EQ(second.divergence().missing_size(), 1);
      EXPECT_EQ(convert::FromProto(second.divergence().missing(0)), A("(clear e)"));
    } else {
      EXPECT_EQ(second.divergence().missing_size(), 0) << "(clear e) is off the plan";
    }
    session.stream->WritesDone();
    ASSERT_TRUE(session.stream->Read(&second));  // half-close ends the session
    EXPECT_EQ(second.status(), v1::SESSION_STATUS_CANCELLED);
    EXPECT_TRUE(session.stream->Finish().ok());
  }
}

// A look at `atoms` of the session's objects: a text observation whose ground truth the
// server's (oracle) grounder reads, so each look says exactly what the test makes it say.
v1::ExecuteRequest ReportLook(uint32_t step, const std::vector<Atom>& atoms,
                              const v1::ExecuteResponse& first) {
  Observation seen;
  seen.text = "one look";
  seen.truth.emplace();
  seen.truth->objects = convert::ObjectsFromProto(first.initial().problem().objects());
  seen.truth->atoms = atoms;
  v1::ExecuteRequest request;
  request.mutable_report()->set_step(step);
  convert::ToProto(seen, request.mutable_report()->mutable_observation());
  return request;
}

// Half-closes: the session ends CANCELLED, then the stream with OK.
void EndByHalfClose(OpenSession& session) {
  session.stream->WritesDone();
  v1::ExecuteResponse last;
  ASSERT_TRUE(session.stream->Read(&last));
  EXPECT_EQ(last.status(), v1::SESSION_STATUS_CANCELLED);
  EXPECT_TRUE(session.stream->Finish().ok());
}

TEST_F(ExecutionServiceTest, LooksConfirmTheStartAndOutvoteAMisreading) {
  const TaskSpec spec{"pddl", kBlocksDomain, kSmallProblem, ""};
  v1::ExecuteRequest start = Start(spec, v1::ATOM_SCOPE_ALL);
  start.mutable_start()->mutable_monitor()->mutable_max_looks()->set_value(3);
  start.mutable_start()->mutable_monitor()->mutable_look_margin()->set_value(2);
  OpenSession session(*PlannerStub(), start);
  // The start was grounded from one look: before acting, the session asks for another.
  const v1::ExecuteResponse& first = session.first;
  EXPECT_EQ(first.status(), v1::SESSION_STATUS_RUNNING);
  EXPECT_TRUE(first.look_again());
  EXPECT_FALSE(first.has_next_action());
  ASSERT_EQ(first.plan().actions_size(), 2);  // the tentative plan: pick-up a, stack a b
  const std::vector<Atom> init = convert::AtomsFromProto(first.initial().problem().init());
  v1::ExecuteResponse confirmed;
  ASSERT_TRUE(session.Exchange(ReportLook(0, init, first), confirmed));
  EXPECT_FALSE(confirmed.look_again());
  EXPECT_EQ(confirmed.looks(), 2);
  EXPECT_FALSE(confirmed.replanned());
  ASSERT_EQ(confirmed.next_action().name(), first.plan().actions(0).name());

  // After pick-up a, one look misses (holding a): the session looks again instead of
  // replanning, and the two looks after it outvote the misreading.
  const std::vector<Atom> predicted = convert::AtomsFromProto(first.predicted(0).atoms());
  const std::vector<v1::ExecuteRequest> looks = {
      ReportLook(0, Without(predicted, A("(holding a)")), first), ReportLook(0, predicted, first),
      ReportLook(0, predicted, first)};
  for (size_t i = 0; i < looks.size(); ++i) {
    v1::ExecuteResponse answer;
    ASSERT_TRUE(session.Exchange(looks[i], answer));
    EXPECT_EQ(answer.status(), v1::SESSION_STATUS_RUNNING);
    EXPECT_EQ(answer.look_again(), i + 1 < looks.size()) << i;
    EXPECT_EQ(answer.looks(), static_cast<int>(i + 1));
    if (answer.look_again()) {
      EXPECT_FALSE(answer.has_next_action());
      EXPECT_EQ(answer.step(), 0u);
      continue;
    }
    EXPECT_EQ(answer.step(), 1u);
    EXPECT_EQ(answer.divergence().missing_size() + answer.divergence().unexpected_size(), 0);
    EXPECT_FALSE(answer.replanned());
    EXPECT_EQ(answer.next_action().name(), first.plan().actions(1).name());
  }
  EndByHalfClose(session);
}

TEST_F(ExecutionServiceTest, TwoAgreeingLooksConfirmADivergence) {
  const TaskSpec spec{"pddl", kBlocksDomain, kSmallProblem, ""};
  v1::ExecuteRequest start = Start(spec, v1::ATOM_SCOPE_ALL);
  start.mutable_start()->mutable_monitor()->mutable_max_looks()->set_value(5);
  OpenSession session(*PlannerStub(), start);
  const v1::ExecuteResponse& first = session.first;
  const std::vector<Atom> init = convert::AtomsFromProto(first.initial().problem().init());
  v1::ExecuteResponse answer;
  ASSERT_TRUE(session.Exchange(ReportLook(0, init, first), answer));
  ASSERT_FALSE(answer.look_again());
  // The grasp slipped: the scene is still the start, and two looks agree on it.
  ASSERT_TRUE(session.Exchange(ReportLook(0, init, first), answer));
  EXPECT_TRUE(answer.look_again());
  ASSERT_TRUE(session.Exchange(ReportLook(0, init, first), answer));
  EXPECT_FALSE(answer.look_again());
  EXPECT_EQ(answer.looks(), 2);
  EXPECT_GT(answer.divergence().missing_size(), 0);
  EXPECT_TRUE(answer.replanned());
  EXPECT_EQ(answer.next_action().name(), first.plan().actions(0).name());  // pick-up a again
  EndByHalfClose(session);
}

TEST_F(ExecutionServiceTest, UnsolvableObservedStateFailsWithAReason) {
  const TaskSpec spec{"pddl", kBlocksDomain, kSmallProblem, ""};
  OpenSession session(*PlannerStub(), Start(spec));
  // The hand is seen neither empty nor full: no action applies any more.
  std::vector<Atom> seen = convert::AtomsFromProto(session.first.initial().problem().init());
  seen = Without(seen, A("(handempty robot)"));
  // The first such observation is taken for a misreading: the prediction is kept.
  v1::ExecuteResponse first, second;
  ASSERT_TRUE(session.Exchange(ReportAtoms(0, seen), first));
  EXPECT_EQ(first.status(), v1::SESSION_STATUS_RUNNING);
  EXPECT_EQ(first.replan().outcome(), v1::OUTCOME_UNSOLVABLE);
  EXPECT_FALSE(first.replanned());
  EXPECT_NE(first.reason().find("kept the prediction"), std::string::npos) << first.reason();
  EXPECT_EQ(first.next_action().name(), session.first.plan().actions(1).name());
  // The second in a row confirms it.
  ASSERT_TRUE(session.Exchange(ReportAtoms(1, seen), second));
  EXPECT_EQ(second.status(), v1::SESSION_STATUS_FAILED);
  EXPECT_TRUE(second.replanned());
  EXPECT_EQ(second.replan().outcome(), v1::OUTCOME_UNSOLVABLE);
  EXPECT_NE(second.reason().find("unreachable from the observed state"), std::string::npos)
      << second.reason();
  EXPECT_FALSE(second.has_next_action());
  EXPECT_FALSE(session.stream->Read(&second));
  EXPECT_TRUE(session.stream->Finish().ok());
}

TEST_F(ExecutionServiceTest, MaxReplansZeroFailsOnTheFirstBrokenPlan) {
  const TaskSpec spec{"pddl", kBlocksDomain, kSmallProblem, ""};
  v1::ExecuteRequest start = Start(spec);
  start.mutable_start()->mutable_monitor()->mutable_max_replans()->set_value(0);
  OpenSession session(*PlannerStub(), start);
  v1::ExecuteRequest failed;
  failed.mutable_report()->set_step(0);
  failed.mutable_report()->set_action_failed(true);  // nothing seen: no effect assumed
  v1::ExecuteResponse second;
  ASSERT_TRUE(session.Exchange(failed, second));
  EXPECT_EQ(second.status(), v1::SESSION_STATUS_FAILED);
  EXPECT_NE(second.reason().find("limit of 0 replans"), std::string::npos) << second.reason();
  EXPECT_TRUE(session.stream->Finish().ok());
}

TEST_F(ExecutionServiceTest, StopEndsTheSessionAsCancelled) {
  const TaskSpec spec{"pddl", kBlocksDomain, kSmallProblem, ""};
  OpenSession session(*PlannerStub(), Start(spec));
  v1::ExecuteRequest stop;
  stop.mutable_stop()->set_reason("operator pressed stop");
  v1::ExecuteResponse response;
  ASSERT_TRUE(session.Exchange(stop, response));
  EXPECT_EQ(response.status(), v1::SESSION_STATUS_CANCELLED);
  EXPECT_EQ(response.reason(), "operator pressed stop");
  EXPECT_TRUE(session.stream->Finish().ok());
}

TEST_F(ExecutionServiceTest, CancelledStreamLeavesNoSession) {
  OwnExecutionServer own(*services_, server::ExecutionServiceOptions());
  const double active_before =
      testing::MetricValue(own.metrics(), "symbolizer_execution_sessions_active");
  OpenSession session(own.stub(), Start(Blocks("problem1.pddl")));
  EXPECT_EQ(own.service().active_sessions(), 1);
  session.context.TryCancel();
  v1::ExecuteResponse response;
  EXPECT_FALSE(session.stream->Read(&response));
  EXPECT_EQ(session.stream->Finish().error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_TRUE(own.Drained());
  EXPECT_EQ(testing::MetricValue(own.metrics(), "symbolizer_execution_sessions_active"),
            active_before);
}

TEST_F(ExecutionServiceTest, IdleSessionIsReaped) {
  server::ExecutionServiceOptions options;
  options.idle_timeout = absl::Milliseconds(300);
  OwnExecutionServer own(*services_, options);
  OpenSession session(own.stub(), Start(Blocks("problem1.pddl")));
  const auto waited = std::chrono::steady_clock::now();
  v1::ExecuteResponse response;
  EXPECT_FALSE(session.stream->Read(&response));  // the controller goes quiet
  EXPECT_GE(std::chrono::steady_clock::now() - waited, std::chrono::milliseconds(250));
  const grpc::Status status = session.stream->Finish();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << status.error_message();
  EXPECT_TRUE(own.Drained());
}

// The service holds a session's searches to its memory bound: A* on blocks_medium/problem10
// (gigabytes unbounded) ends BUDGET_EXHAUSTED near 64 MiB and the session fails with no plan.
TEST_F(ExecutionServiceTest, SearchesStayWithinTheServicesMemoryBound) {
  server::ExecutionServiceOptions options;
  options.max_plan_memory_bytes = int64_t{64} << 20;
  OwnExecutionServer own(*services_, options);
  v1::ExecuteRequest start =
      Start(TaskSpec{"pddl", ReadTestFile(SharedDataPath("pddlgym/blocks_medium.pddl")),
                     ReadTestFile(SharedDataPath("pddlgym/blocks_medium/problem10.pddl")), ""});
  start.mutable_start()->mutable_plan()->set_engine("astar");
  OpenSession session(own.stub(), start);
  EXPECT_EQ(session.first.initial().outcome(), v1::OUTCOME_BUDGET_EXHAUSTED);
  EXPECT_LE(session.first.initial().stats().peak_memory_bytes(), int64_t{80} << 20);
  EXPECT_EQ(session.first.status(), v1::SESSION_STATUS_FAILED);
}

TEST_F(ExecutionServiceTest, SessionLimitIsResourceExhausted) {
  server::ExecutionServiceOptions options;
  options.max_sessions = 2;
  OwnExecutionServer own(*services_, options);
  const TaskSpec spec{"pddl", kBlocksDomain, kSmallProblem, ""};
  grpc::ClientContext c1, c2, c3;
  std::unique_ptr<Stream> s1 = own.stub().Execute(&c1), s2 = own.stub().Execute(&c2);
  v1::ExecuteResponse response;
  for (Stream* s : {s1.get(), s2.get()}) {
    ASSERT_TRUE(s->Write(Start(spec)));
    ASSERT_TRUE(s->Read(&response));
  }
  std::unique_ptr<Stream> s3 = own.stub().Execute(&c3);
  s3->Write(Start(spec));
  EXPECT_FALSE(s3->Read(&response));
  EXPECT_EQ(s3->Finish().error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  c1.TryCancel();
  c2.TryCancel();
  s1->Finish();
  s2->Finish();
  EXPECT_TRUE(own.Drained());
  // Freed slots are usable again.
  grpc::ClientContext c4;
  std::unique_ptr<Stream> s4 = own.stub().Execute(&c4);
  ASSERT_TRUE(s4->Write(Start(spec)));
  EXPECT_TRUE(s4->Read(&response));
  c4.TryCancel();
  s4->Finish();
}

// Sends `requests` in order on a fresh stream, reading one response after each
// but the last; returns the final status.
grpc::Status Converse(v1::ExecutionService::Stub& stub,
                      const std::vector<v1::ExecuteRequest>& requests) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  std::unique_ptr<Stream> stream = stub.Execute(&context);
  v1::ExecuteResponse response;
  for (const v1::ExecuteRequest& r : requests) {
    if (!stream->Write(r)) break;
    if (!stream->Read(&response)) break;
  }
  return stream->Finish();
}

TEST_F(ExecutionServiceTest, MalformedOrOutOfOrderMessagesAreInvalidArgument) {
  const TaskSpec spec{"pddl", kBlocksDomain, kSmallProblem, ""};
  auto stub = PlannerStub();
  v1::ExecuteRequest nothing_seen;
  nothing_seen.mutable_report()->set_step(0);
  v1::ExecuteRequest bad_world = Start(spec);
  bad_world.mutable_start()->mutable_plan()->set_world("no-such-world");
  v1::ExecuteRequest negative = Start(spec);
  negative.mutable_start()->mutable_monitor()->mutable_max_replans()->set_value(-1);
  v1::ExecuteRequest no_looks = Start(spec);
  no_looks.mutable_start()->mutable_monitor()->mutable_max_looks()->set_value(0);
  v1::ExecuteRequest no_margin = Start(spec);
  no_margin.mutable_start()->mutable_monitor()->mutable_look_margin()->set_value(0);
  const std::vector<std::pair<std::string, std::vector<v1::ExecuteRequest>>> cases = {
      {"report first", {ReportAtoms(0, {})}},
      {"empty message", {v1::ExecuteRequest()}},
      {"second start", {Start(spec), Start(spec)}},
      {"wrong step", {Start(spec), ReportAtoms(3, {})}},
      {"nothing seen", {Start(spec), nothing_seen}},
      {"unknown predicate", {Start(spec), ReportAtoms(0, {A("(floating a)")})}},
      {"unknown object", {Start(spec), ReportAtoms(0, {A("(clear zz)")})}},
      {"unknown world", {bad_world}},
      {"negative max_replans", {negative}},
      {"max_looks 0", {no_looks}},
      {"look_margin 0", {no_margin}},
  };
  for (const auto& [name, requests] : cases) {
    const grpc::Status status = Converse(*stub, requests);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT)
        << name << ": " << status.error_message();
  }
}

TEST_F(ExecutionServiceTest, AReplanLeavesTimeToAnswerBeforeTheStreamDeadline) {
  // Before: the replan's search (anytime, no replan budget) ran up to the stream's deadline,
  // and the controller got a bare DEADLINE_EXCEEDED instead of an answer.
  const TaskSpec spec{"pddl", ReadTestFile(SharedDataPath("pddlgym/blocks_medium.pddl")),
                      ReadTestFile(SharedDataPath("pddlgym/blocks_medium/problem39.pddl")), ""};
  v1::ExecuteRequest start = Start(spec);
  start.mutable_start()->mutable_plan()->mutable_budget()->set_max_seconds(1.5);
  auto stub = PlannerStub();
  grpc::ClientContext context;
  const auto begun = std::chrono::steady_clock::now();
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(8));
  std::unique_ptr<Stream> stream = stub->Execute(&context);
  ASSERT_TRUE(stream->Write(start));
  v1::ExecuteResponse first, second;
  ASSERT_TRUE(stream->Read(&first));
  ASSERT_EQ(first.status(), v1::SESSION_STATUS_RUNNING) << first.reason();
  v1::ExecuteRequest failed;
  failed.mutable_report()->set_step(first.step());
  failed.mutable_report()->set_action_failed(true);
  ASSERT_TRUE(stream->Write(failed));
  ASSERT_TRUE(stream->Read(&second)) << stream->Finish().error_message();
  EXPECT_TRUE(second.replanned());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - begun).count(), 8.0);
  context.TryCancel();
}

TEST_F(ExecutionServiceTest, AMalformedMessageMidStreamIsInvalidArgumentNamingIt) {
  // Before: bytes that are no ExecuteRequest, after a good start, ended the session like the
  // client's half-close: stream status OK, session CANCELLED "the client closed the stream".
  const TaskSpec spec{"pddl", kBlocksDomain, kSmallProblem, ""};
  grpc::GenericStub generic(client::MakeChannel(services_->planner_address()));
  for (const std::string& garbage :
       {std::string("\x0a\xff\xff\xff\xff\x0f", 6), std::string("\x12\x02\xc3\x28", 4)}) {
    for (const bool after_start : {false, true}) {
      grpc::ClientContext context;
      context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
      grpc::CompletionQueue cq;
      auto call = generic.PrepareCall(&context, "/symbolizer.v1.ExecutionService/Execute", &cq);
      void* tag;
      bool ok;
      call->StartCall(reinterpret_cast<void*>(1));
      cq.Next(&tag, &ok);
      auto send = [&](const std::string& bytes) {
        grpc::Slice slice(bytes);
        grpc::ByteBuffer buffer(&slice, 1);
        call->Write(buffer, reinterpret_cast<void*>(2));
        cq.Next(&tag, &ok);
      };
      grpc::ByteBuffer reply;
      if (after_start) {
        send(Start(spec).SerializeAsString());
        call->Read(&reply, reinterpret_cast<void*>(3));
        cq.Next(&tag, &ok);
        EXPECT_TRUE(ok);
      }
      send(garbage);
      grpc::Status status;
      call->Finish(&status, reinterpret_cast<void*>(4));
      while (cq.Next(&tag, &ok) && tag != reinterpret_cast<void*>(4)) {
      }
      EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
      EXPECT_THAT(status.error_message(), HasSubstr(absl::StrCat("message ", after_start ? 2 : 1,
                                                                 " of the stream is not a valid "
                                                                 "symbolizer.v1.ExecuteRequest")));
      cq.Shutdown();
      while (cq.Next(&tag, &ok)) {
      }
    }
  }
}

TEST_F(ExecutionServiceTest, OversizedObservationsAndPlansAreRefusedAtOnce) {
  // Before: a 100 MB text report was accepted and held, and a 60,000-step plan was replayed
  // for 17 s into a reply of tens of megabytes.
  const TaskSpec spec{"pddl", kBlocksDomain, kSmallProblem, ""};
  auto stub = PlannerStub();
  v1::ExecuteRequest huge;
  huge.mutable_report()->set_step(0);
  huge.mutable_report()->mutable_observation()->set_text(
      std::string(kMaxObservationBytes + 1, 'x'));
  const grpc::Status report = Converse(*stub, {Start(spec), huge});
  EXPECT_EQ(report.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << report.error_message();
  EXPECT_THAT(report.error_message(), HasSubstr("larger than the limit of"));

  auto planner = v1::PlannerService::NewStub(client::MakeChannel(services_->planner_address()));
  v1::ValidateRequest validate;
  validate.set_domain_pddl(spec.domain_pddl);
  validate.set_problem_pddl(spec.problem_pddl);
  const GroundAction pick_up{"pick-up", {"a"}};
  for (size_t i = 0; i <= kMaxPlanSteps; ++i) {
    convert::ToProto(pick_up, validate.mutable_plan()->add_actions());
  }
  v1::ValidateResponse response;
  grpc::ClientContext context;
  const grpc::Status status = planner->Validate(&context, validate, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr("steps is longer than the limit of 10000"));
}

TEST_F(ExecutionServiceTest, ValidateFindsTheFirstFailingStep) {
  auto planner = v1::PlannerService::NewStub(client::MakeChannel(services_->planner_address()));
  const TaskSpec spec{"pddl", kBlocksDomain, kSmallProblem, ""};
  v1::ValidateRequest request;
  request.set_domain_pddl(spec.domain_pddl);
  request.set_problem_pddl(spec.problem_pddl);
  auto add = [&](const std::string& text) {
    convert::ToProto(*ParseGroundAction(text), request.mutable_plan()->add_actions());
  };
  v1::ValidateResponse response;
  {
    add("(pick-up a robot)");
    add("(stack a b robot)");
    grpc::ClientContext context;
    ASSERT_TRUE(planner->Validate(&context, request, &response).ok());
    EXPECT_TRUE(response.reaches_goal());
    EXPECT_EQ(response.steps_applied(), 2u);
    EXPECT_EQ(response.trajectory_size(), 2);
  }
  {
    request.mutable_plan()->mutable_actions()->DeleteSubrange(1, 1);
    grpc::ClientContext context;
    ASSERT_TRUE(planner->Validate(&context, request, &response).ok());
    EXPECT_FALSE(response.reaches_goal());
    EXPECT_FALSE(response.step_failed());
    ASSERT_EQ(response.unsatisfied_goal_size(), 1);
  }
  {
    request.clear_plan();
    add("(pick-up a robot)");
    add("(pick-up b robot)");  // the hand is full
    grpc::ClientContext context;
    ASSERT_TRUE(planner->Validate(&context, request, &response).ok());
    EXPECT_FALSE(response.reaches_goal());
    EXPECT_TRUE(response.step_failed());
    EXPECT_EQ(response.steps_applied(), 1u);
    EXPECT_NE(response.reason().find("(pick-up b robot)"), std::string::npos) << response.reason();
  }
  {
    // A symbolic start: b already on a; the goal (on b a) holds with no plan at
    // all.
    v1::ValidateRequest symbolic;
    symbolic.set_domain_pddl(spec.domain_pddl);
    for (const char* text : {"(on b a)", "(ontable a)", "(clear b)", "(handempty robot)"}) {
      convert::ToProto(A(text), symbolic.mutable_symbolic()->add_atoms());
    }
    for (const char* name : {"a", "b"}) {
      v1::Object* o = symbolic.mutable_symbolic()->add_objects();
      o->set_name(name);
      o->set_type("block");
    }
    v1::Object* robot = symbolic.mutable_symbolic()->add_objects();
    robot->set_name("robot");
    robot->set_type("robot");
    grpc::ClientContext c1;
    EXPECT_EQ(planner->Validate(&c1, symbolic, &response).error_code(),
              grpc::StatusCode::INVALID_ARGUMENT);  // no goal
    convert::ToProto(A("(on b a)"), symbolic.mutable_goal_atoms()->add_literals());
    grpc::ClientContext c2;
    ASSERT_TRUE(planner->Validate(&c2, symbolic, &response).ok());
    EXPECT_TRUE(response.reaches_goal());
  }
  {
    grpc::ClientContext context;
    EXPECT_EQ(planner->Validate(&context, v1::ValidateRequest(), &response).error_code(),
              grpc::StatusCode::INVALID_ARGUMENT);
  }
}

TEST_F(ExecutionServiceTest, PlannerProxiesGrounding) {
  auto grounding = v1::GroundingService::NewStub(client::MakeChannel(services_->planner_address()));
  TrueWorld world(Blocks("problem1.pddl"));
  v1::ExecuteRequest seen = world.Report(0);
  absl::StatusOr<pddl::Domain> domain = pddl::ParseDomain(kBlocksDomain, "domain");
  ASSERT_TRUE(domain.ok());
  v1::GroundStateRequest request;
  convert::ToProto(domain->vocabulary(), request.mutable_vocabulary());
  *request.mutable_observation() = seen.report().observation();
  v1::GroundStateResponse response;
  grpc::ClientContext context;
  ASSERT_TRUE(grounding->GroundState(&context, request, &response).ok());
  EXPECT_EQ(response.objects_size(), 5);
  EXPECT_GT(response.atoms_size(), 9);
}

}  // namespace
}  // namespace symbolizer
