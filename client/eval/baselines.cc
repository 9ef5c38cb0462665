#include "client/eval/baselines.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <utility>

#include "absl/strings/str_cat.h"
#include "client/eval/replay.h"
#include "core/grounding/vlm/planning.h"
#include "core/grounding/vlm/prompts.h"
#include "core/grounding/vlm/schema.h"

namespace symbolizer::eval {
namespace {

// What the model is told the goal is: the instruction when the instance has one (ProDG), else
// the goal literals.
std::string GoalFor(const Instance& instance, const TaskInfo& task) {
  if (!instance.goal_text.empty()) return instance.goal_text;
  return vlm::AtomsLine(task.GoalAtoms());
}

std::string StatusText(const absl::Status& s) {
  return absl::StrCat(absl::StatusCodeToString(s.code()), ": ", s.message());
}

// The model's estimate of the steps left, from the state's atoms (PDDLGym action literals left
// out: they describe choices, not the scene) and the goal.
class VlmStateEvaluator : public StateEvaluator {
 public:
  VlmStateEvaluator(vlm::VlmClient& client, std::string goal_text, Deadline deadline)
      : client_(client), goal_text_(std::move(goal_text)), deadline_(deadline) {}

  // The batch's requests go out kParallel at a time (the client is thread-safe); the values, and
  // so the search, do not depend on the order the replies arrive in.
  absl::Status Evaluate(const TaskInfo& task, absl::Span<const StateView> states,
                        std::vector<int64_t>& values) override {
    constexpr size_t kParallel = 4;
    const std::vector<Object> objects = task.vocabulary.WithoutConstants(task.objects);
    const std::string goal = goal_text_.empty() ? vlm::AtomsLine(task.GoalAtoms()) : goal_text_;
    std::vector<std::vector<Atom>> atoms(states.size());
    for (size_t i = 0; i < states.size(); ++i) {
      for (Atom& a : task.AtomsOf(states[i])) {
        if (!vlm::IsActionLiteral(task.vocabulary, a.predicate)) atoms[i].push_back(std::move(a));
      }
    }
    std::vector<absl::StatusOr<vlm::StateScore>> scores(states.size(),
                                                        absl::UnknownError("not scored"));
    std::vector<GroundingUsage> spent(states.size());
    std::atomic<size_t> next{0};
    auto work = [&] {
      for (size_t i = next++; i < states.size(); i = next++) {
        vlm::StateScoreQuery query{task.vocabulary, objects, atoms[i], goal};
        scores[i] = vlm::RequestStateScore(client_, query, deadline_, &spent[i]);
      }
    };
    std::vector<std::thread> workers;
    for (size_t t = 1; t < std::min(kParallel, states.size()); ++t) workers.emplace_back(work);
    work();
    for (std::thread& w : workers) w.join();
    for (size_t i = 0; i < states.size(); ++i) {
      usage_ += spent[i];
      if (!scores[i].ok()) return scores[i].status();
      values.push_back(scores[i]->steps_to_goal);
    }
    return absl::OkStatus();
  }

  const GroundingUsage& usage() const { return usage_; }

 private:
  vlm::VlmClient& client_;
  std::string goal_text_;
  Deadline deadline_;
  GroundingUsage usage_;
};

}  // namespace

std::vector<std::string> PlanningMethods() {
  return {kMethodSymbolizer, kMethodVlmPlan, kMethodVlmHeuristic};
}

InstanceResult RunVlmPlanInstance(const Instance& instance, vlm::VlmClient& client,
                                  SimulatorPort& simulator, const RunConfig& config) {
  const auto started = std::chrono::steady_clock::now();
  InstanceResult r = ResultFor(instance, kMethodVlmPlan);
  r.engine = "none";
  const Deadline deadline = InstanceDeadline(config);
  auto finish = [&]() {
    r.total_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return r;
  };
  // The scene as a robot would see it: the instance's own image, else the world's rendering of
  // the true initial state.
  absl::StatusOr<ResetResult> truth =
      simulator.Reset(instance.spec, !instance.observation.has_value(), deadline);
  if (!truth.ok()) {
    r.error = absl::StrCat("the true task does not compile: ", truth.status().message());
    return finish();
  }
  const TaskInfo& info = truth->info;
  r.size = static_cast<int>(info.objects.size());
  const Observation* scene = instance.observation
                                 ? &*instance.observation
                                 : (truth->observation ? &*truth->observation : nullptr);
  if (scene == nullptr) {
    r.error = absl::StrCat("world ", instance.spec.world, " renders no observation");
    return finish();
  }
  const std::vector<Object> objects = info.vocabulary.WithoutConstants(info.objects);
  const std::string goal = GoalFor(instance, info);
  vlm::PlanQuery query{info.vocabulary, objects, info.actions, *scene, goal};
  const int64_t requests_before = client.http_requests();
  absl::StatusOr<vlm::PlanAnswer> answer = vlm::RequestPlan(client, query, deadline, &r.usage);
  // Every request counts, also those of a call that failed.
  r.usage.vlm_calls = client.http_requests() - requests_before;
  if (!answer.ok()) {
    r.error = StatusText(answer.status());
    return finish();
  }
  r.outcome = SearchOutcome::kSolved;  // the model answered a plan; the replay judges it
  r.plan_length = static_cast<int>(answer->plan.size());
  JudgeByReplay(simulator, instance.spec, answer->plan, deadline, r);
  return finish();
}

InstanceResult RunVlmHeuristicInstance(const Instance& instance, Grounder& grounder,
                                       vlm::VlmClient& client, SimulatorPort& simulator,
                                       const RunConfig& config) {
  VlmStateEvaluator evaluator(client, instance.goal_text, InstanceDeadline(config));
  RunConfig heuristic = config;
  heuristic.engine = "gbfs-custom";
  heuristic.engine_options.clear();
  heuristic.method = kMethodVlmHeuristic;
  heuristic.evaluator = &evaluator;
  Instance own_engine = instance;
  own_engine.engine.clear();  // the protocol's engine (ProDG: astar) is what is replaced here
  const int64_t requests_before = client.http_requests();
  InstanceResult r = RunInstance(own_engine, grounder, simulator, heuristic);
  GroundingUsage scoring = evaluator.usage();
  scoring.vlm_calls = client.http_requests() - requests_before;  // failed calls included
  r.usage += scoring;
  return r;
}

}  // namespace symbolizer::eval
