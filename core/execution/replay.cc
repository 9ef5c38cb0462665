#include "core/execution/replay.h"

#include <algorithm>
#include <utility>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"
#include "core/pddl/pddl.h"
#include "core/pddl/writer.h"
#include "core/util/status_macros.h"

namespace symbolizer::execution {

std::vector<Atom> UnsatisfiedGoal(const std::vector<Atom>& goal, const std::vector<Atom>& atoms) {
  const absl::flat_hash_set<Atom> holds(atoms.begin(), atoms.end());
  std::vector<Atom> out;
  for (const Atom& literal : goal) {
    if (holds.contains(literal.Positive()) == literal.negated) out.push_back(literal);
  }
  return out;
}

bool GoalHolds(const std::vector<Atom>& goal, const std::vector<Atom>& atoms) {
  return UnsatisfiedGoal(goal, atoms).empty();
}

absl::StatusOr<Replay> ReplayPlan(SimulatorPort& simulator, const TaskSpec& spec,
                                  const TaskInfo& info, const State& start,
                                  const std::vector<ActionId>& plan, const CallContext& call) {
  Replay replay;
  const State* state = &start;
  for (size_t i = 0; i < plan.size(); ++i) {
    SYM_ASSIGN_OR_RETURN(std::optional<State> next, simulator.Step(spec, *state, plan[i], call));
    if (!next) {
      replay.failed_step = i;
      return replay;
    }
    replay.states.push_back(std::move(*next));
    state = &replay.states.back();
  }
  replay.reaches_goal = info.IsGoal(state->view());
  return replay;
}

absl::StatusOr<Validation> Validate(SimulatorPort& simulator, const ValidateQuery& query,
                                    const CallContext& call) {
  const bool symbolic = !query.objects.empty() || !query.init.empty();
  if (symbolic == !query.problem_pddl.empty()) {
    return absl::InvalidArgumentError("give exactly one start: problem_pddl or a symbolic state");
  }
  TaskSpec spec{query.world.empty() ? "pddl" : query.world, query.domain_pddl, query.problem_pddl,
                query.world_options_json};
  if (symbolic) {
    if (query.domain_pddl.empty()) {
      return absl::InvalidArgumentError("a symbolic start needs domain_pddl");
    }
    if (query.goal.empty()) return absl::InvalidArgumentError("a symbolic start needs a goal");
    SYM_ASSIGN_OR_RETURN(pddl::Domain domain, pddl::ParseDomain(query.domain_pddl, "domain"));
    const Vocabulary& vocabulary = domain.vocabulary();
    const std::vector<Object> objects = vocabulary.WithoutConstants(query.objects);
    for (const Object& o : objects) {
      if (!pddl::IsPddlName(o.name) || !vocabulary.HasType(o.type)) {
        return absl::InvalidArgumentError(
            absl::StrCat("object '", o.name, "' of type '", o.type, "' is not valid here"));
      }
    }
    for (const Atom& a : query.init) {
      if (a.negated) return absl::InvalidArgumentError("a state lists only positive atoms");
      SYM_RETURN_IF_ERROR(vocabulary.CheckAtom(a, objects));
    }
    for (const Atom& a : query.goal)
      SYM_RETURN_IF_ERROR(vocabulary.CheckAtom(a.Positive(), objects));
    spec.problem_pddl =
        pddl::WriteProblem(vocabulary.domain_name, "validate", objects, query.init, query.goal);
  }
  SYM_ASSIGN_OR_RETURN(ResetResult compiled, simulator.Reset(spec, false, call));
  const TaskInfo& info = compiled.info;
  const std::vector<Atom> goal = query.goal.empty() ? info.GoalAtoms() : query.goal;

  Validation out;
  std::vector<ActionId> ids;
  std::optional<size_t> unknown;
  for (size_t i = 0; i < query.plan.size(); ++i) {
    std::optional<ActionId> id = info.FindAction(query.plan[i]);
    if (!id) {
      unknown = i;
      break;
    }
    ids.push_back(*id);
  }
  SYM_ASSIGN_OR_RETURN(Replay replay, ReplayPlan(simulator, spec, info, info.initial, ids, call));
  for (const State& s : replay.states) out.trajectory.push_back(info.AtomsOf(s.view()));
  out.steps_applied = replay.states.size();
  out.unsatisfied_goal = UnsatisfiedGoal(
      goal, out.trajectory.empty() ? info.AtomsOf(info.initial.view()) : out.trajectory.back());
  if (replay.failed_step || unknown) {
    out.step_failed = true;
    const GroundAction& failed = query.plan[out.steps_applied];
    out.reason =
        replay.failed_step
            ? absl::StrCat("step ", out.steps_applied, " ", failed.ToString(), " is not applicable")
            : absl::StrCat("step ", out.steps_applied, " ", failed.ToString(),
                           " is not an action of the task");
  } else if (!out.unsatisfied_goal.empty()) {
    out.reason = absl::StrCat("the plan ends with ", out.unsatisfied_goal.size(),
                              " goal literal(s) unsatisfied, first ",
                              out.unsatisfied_goal.front().ToString());
  }
  out.reaches_goal = out.reason.empty();
  return out;
}

}  // namespace symbolizer::execution
