#include "client/eval/runner.h"

#include <chrono>
#include <utility>

#include "absl/strings/str_cat.h"
#include "client/eval/replay.h"
#include "core/planner/planner.h"

namespace symbolizer::eval {
namespace {

// When the pipeline rejected the grounded problem (e.g. a physics world cannot realise a
// spurious atom) the planner reports no grounding; ground the same observation again (the
// backends are deterministic for one observation) so the F1 of what failed is still measured.
void MeasureGrounding(const Instance& instance, const TaskInfo& info, Grounder& grounder,
                      SimulatorPort& simulator, const Deadline& deadline, InstanceResult& r) {
  std::optional<Observation> observation = instance.observation;
  if (!observation) {
    absl::StatusOr<ResetResult> rendered = simulator.Reset(instance.spec, true, deadline);
    if (!rendered.ok() || !rendered->observation) return;
    observation = std::move(rendered->observation);
  }
  absl::StatusOr<GroundedState> grounded =
      grounder.GroundState(info.vocabulary, *observation, deadline);
  if (!grounded.ok()) return;
  std::vector<Atom> true_atoms =
      observation->truth ? observation->truth->atoms : info.AtomsOf(info.initial.view());
  std::vector<Object> true_objects =
      observation->truth ? observation->truth->objects : info.objects;
  r.objects = MatchObjects(info.vocabulary.WithoutConstants(grounded->objects),
                           info.vocabulary.WithoutConstants(true_objects));
  r.atoms = MatchAtoms(grounded->atoms, true_atoms);
}

}  // namespace

Deadline InstanceDeadline(const RunConfig& config) {
  return config.instance_deadline_seconds > 0
             ? Deadline::In(absl::Seconds(config.instance_deadline_seconds))
             : Deadline::Infinite();
}

void JudgeByReplay(SimulatorPort& simulator, const TaskSpec& truth,
                   const std::vector<GroundAction>& plan, const Deadline& deadline,
                   InstanceResult& r) {
  absl::StatusOr<ReplayResult> replay = ReplayPlan(simulator, truth, plan, deadline);
  if (!replay.ok()) {
    r.error = absl::StrCat("replay in the true world: ", replay.status().message());
    return;
  }
  r.success = replay->reached_goal;
  r.failure = replay->failure;
  if (!r.success) return;
  // A world that completes the given :init (viplan-household) planned for the completed state:
  // the plan must also reach the goal on that PDDL, in the generic `pddl` world (or in the same
  // world when the spec relies on its built-in domain; completing a complete :init adds nothing).
  absl::StatusOr<ResetResult> reset = simulator.Reset(truth, false, deadline);
  if (!reset.ok() || reset->completed_problem_pddl.empty()) return;
  const TaskSpec completed{truth.domain_pddl.empty() ? truth.world : "pddl", truth.domain_pddl,
                           reset->completed_problem_pddl, ""};
  absl::StatusOr<ReplayResult> on_completed = ReplayPlan(simulator, completed, plan, deadline);
  if (!on_completed.ok()) {
    r.error =
        absl::StrCat("replay on the completed initial state: ", on_completed.status().message());
    r.success = false;
  } else if (!on_completed->reached_goal) {
    r.success = false;
    r.failure = absl::StrCat("on the completed initial state: ", on_completed->failure);
  }
}

PlanRequest PlanRequestFor(const Instance& instance, const RunConfig& config) {
  PlanRequest request;
  request.world = instance.spec.world;
  request.world_options_json = instance.spec.options_json;
  request.domain_pddl = instance.spec.domain_pddl;
  if (instance.observation) {
    request.observation = instance.observation;
    request.goal_text = instance.goal_text;
  } else {
    request.problem_pddl = instance.spec.problem_pddl;
    request.ground_observation = true;
  }
  request.engine = instance.engine.empty() ? config.engine : instance.engine;
  request.engine_options = config.engine_options;
  return request;
}

InstanceResult ResultFor(const Instance& instance, const std::string& method) {
  InstanceResult r;
  r.suite = instance.suite;
  r.group = instance.group;
  r.name = instance.name;
  r.world = instance.spec.world;
  r.method = method;
  return r;
}

InstanceResult RunInstance(const Instance& instance, Grounder& grounder, SimulatorPort& simulator,
                           const RunConfig& config) {
  const auto started = std::chrono::steady_clock::now();
  InstanceResult r = ResultFor(instance, "symbolizer");
  r.engine = instance.engine.empty() ? config.engine : instance.engine;
  r.noise_rate = config.noise_rate;
  r.method = config.method;
  const Deadline deadline = InstanceDeadline(config);
  auto finish = [&]() {
    r.total_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return r;
  };

  // The truth: the true task as the world compiles it.
  absl::StatusOr<ResetResult> truth = simulator.Reset(instance.spec, false, deadline);
  if (!truth.ok()) {
    r.error = absl::StrCat("the true task does not compile: ", truth.status().message());
    return finish();
  }
  const TaskInfo& info = truth->info;
  r.size = static_cast<int>(info.objects.size());

  const PlanRequest request = PlanRequestFor(instance, config);
  SearchControl control;
  control.budget = config.budget;
  control.deadline = deadline;
  control.evaluator = config.evaluator;
  Planner planner(simulator, grounder);
  absl::StatusOr<PlanResult> planned = planner.Plan(request, control);
  if (!planned.ok()) {
    r.error = std::string(planned.status().message());
    MeasureGrounding(instance, info, grounder, simulator, deadline, r);
    return finish();
  }
  r.outcome = planned->outcome;
  r.stats = planned->stats;
  r.usage = planned->grounding;
  r.valid_on_generated = planned->validated;
  r.plan_length = static_cast<int>(planned->plan.size());

  // Grounding quality of what was planned with.
  std::vector<Object> true_objects;
  std::vector<Atom> true_atoms, true_goal;
  if (instance.observation && instance.observation->truth) {
    true_objects = instance.observation->truth->objects;
    true_atoms = instance.observation->truth->atoms;
    true_goal = instance.observation->truth->goal;
  } else {
    true_objects = info.objects;
    true_atoms = info.AtomsOf(info.initial.view());
    true_goal = info.GoalAtoms();
  }
  r.objects = MatchObjects(info.vocabulary.WithoutConstants(planned->objects),
                           info.vocabulary.WithoutConstants(true_objects));
  r.atoms = MatchAtoms(planned->init, true_atoms);
  r.goal = MatchAtoms(planned->goal, true_goal);

  if (planned->outcome != SearchOutcome::kSolved) {
    r.failure = absl::StrCat("search: ", SearchOutcomeName(planned->outcome));
    return finish();
  }
  JudgeByReplay(simulator, instance.spec, planned->plan, deadline, r);
  return finish();
}

const std::string& SuiteKey(const InstanceResult& r) { return r.suite; }
const std::string& GroupKey(const InstanceResult& r) { return r.group; }

std::vector<Summary> Summarize(const std::vector<InstanceResult>& results,
                               const std::string& (*key_of)(const InstanceResult&)) {
  std::vector<Summary> out;
  std::vector<MatchCounts> atoms, objects, goals;
  for (const InstanceResult& r : results) {
    const std::string& key = key_of(r);
    size_t i = 0;
    while (i < out.size() && out[i].key != key) ++i;
    if (i == out.size()) {
      out.push_back(Summary{key});
      atoms.emplace_back();
      objects.emplace_back();
      goals.emplace_back();
    }
    Summary& s = out[i];
    ++s.instances;
    s.successes += r.success;
    s.valid_on_generated += r.valid_on_generated;
    s.errors += !r.error.empty();
    if (r.success) s.mean_plan_length += r.plan_length;
    s.mean_seconds += r.total_seconds;
    s.mean_search_seconds += r.stats.search_seconds;
    s.mean_expanded += static_cast<double>(r.stats.expanded);
    s.vlm_calls += r.usage.vlm_calls;
    atoms[i] += r.atoms;
    objects[i] += r.objects;
    goals[i] += r.goal;
  }
  for (size_t i = 0; i < out.size(); ++i) {
    Summary& s = out[i];
    if (s.successes > 0) s.mean_plan_length /= s.successes;
    s.mean_seconds /= s.instances;
    s.mean_search_seconds /= s.instances;
    s.mean_expanded /= s.instances;
    s.atoms_f1 = atoms[i].F1();
    s.objects_f1 = objects[i].F1();
    s.goal_f1 = goals[i].F1();
  }
  return out;
}

}  // namespace symbolizer::eval
