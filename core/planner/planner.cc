#include "core/planner/planner.h"

#include <algorithm>
#include <chrono>
#include <set>
#include <utility>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"
#include "core/pddl/pddl.h"
#include "core/pddl/writer.h"
#include "core/util/status_macros.h"

namespace symbolizer {
namespace {

// The start and goal as named facts, before they are compiled.
struct GroundedProblem {
  std::string name = "grounded";
  std::vector<Object> objects;
  std::vector<Atom> init;
  std::vector<Atom> goal;  // the default goal (from the problem), if any
  bool has_default_goal = false;
  std::optional<Observation> observation;  // what the start was grounded from, for the goal
};

absl::Status CheckRequest(const PlanRequest& request) {
  if (request.world.empty()) return absl::InvalidArgumentError("no world named");
  const int starts = !request.problem_pddl.empty() + request.observation.has_value() +
                     (!request.objects.empty() || !request.init.empty());
  if (starts != 1) {
    return absl::InvalidArgumentError(absl::StrCat(
        "give exactly one start (problem_pddl, observation, or objects + init); got ", starts));
  }
  if (!request.goal.empty() && !request.goal_text.empty()) {
    return absl::InvalidArgumentError("give goal literals or goal text, not both");
  }
  return absl::OkStatus();
}

// Objects without duplicates and without the domain's constants (PDDL declares those in the
// domain; repeating them in :objects is an error). INVALID_ARGUMENT for unknown types or one
// name with two types.
absl::StatusOr<std::vector<Object>> CleanObjects(const Vocabulary& vocabulary,
                                                 const std::vector<Object>& objects) {
  std::vector<Object> out;
  for (const Object& o : objects) {
    if (!pddl::IsPddlName(o.name)) {
      // The grounded problem is written as PDDL text; a name it cannot carry would change it.
      return absl::InvalidArgumentError(
          absl::StrCat("object name '", o.name,
                       "' is not a PDDL name (lower case letter, then "
                       "letters, digits, '-' or '_')"));
    }
    if (!vocabulary.HasType(o.type)) {
      return absl::InvalidArgumentError(
          absl::StrCat("object '", o.name, "' has unknown type '", o.type, "'"));
    }
    auto is_constant = [&](const Object& c) { return c.name == o.name; };
    if (std::any_of(vocabulary.constants.begin(), vocabulary.constants.end(), is_constant)) {
      continue;
    }
    auto same =
        std::find_if(out.begin(), out.end(), [&](const Object& p) { return p.name == o.name; });
    if (same == out.end()) {
      out.push_back(o);
    } else if (same->type != o.type) {
      return absl::InvalidArgumentError(absl::StrCat("object '", o.name, "' is given two types, '",
                                                     same->type, "' and '", o.type, "'"));
    }
  }
  return out;
}

// Init atoms: positive, well-typed over the objects, without duplicates.
absl::StatusOr<std::vector<Atom>> CleanInit(const Vocabulary& vocabulary,
                                            const std::vector<Object>& objects,
                                            const std::vector<Atom>& init) {
  std::vector<Atom> out;
  absl::flat_hash_set<Atom> seen;
  for (const Atom& a : init) {
    if (a.negated) {
      return absl::InvalidArgumentError(
          absl::StrCat("initial atom ", a.ToString(), " is negated; a state lists what holds"));
    }
    absl::Status ok = vocabulary.CheckAtom(a, objects);
    if (!ok.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("initial state: ", ok.message()));
    }
    if (seen.insert(a).second) out.push_back(a);
  }
  return out;
}

absl::StatusOr<std::vector<Atom>> CleanGoal(const Vocabulary& vocabulary,
                                            const std::vector<Object>& objects,
                                            const std::vector<Atom>& goal) {
  std::vector<Atom> out;
  absl::flat_hash_set<Atom> seen;
  for (const Atom& a : goal) {
    absl::Status ok = vocabulary.CheckAtom(a.Positive(), objects);
    if (!ok.ok()) return absl::InvalidArgumentError(absl::StrCat("goal: ", ok.message()));
    if (seen.insert(a).second) out.push_back(a);
  }
  return out;
}

}  // namespace

Planner::Planner(SimulatorPort& simulator, Grounder& grounder)
    : simulator_(simulator), grounder_(grounder) {}

absl::StatusOr<PlanResult> Planner::Plan(const PlanRequest& request, const SearchControl& control) {
  const auto started = std::chrono::steady_clock::now();
  SYM_RETURN_IF_ERROR(CheckRequest(request));
  const CallContext call = control.call();
  PlanResult result;
  // A cancelled plan stops between stages too, not only inside the search.
  auto cancelled = [&] {
    if (control.cancel == nullptr || !control.cancel->cancelled()) return false;
    result.outcome = SearchOutcome::kCancelled;
    result.validated = false;
    result.total_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return true;
  };

  TaskSpec original{request.world, request.domain_pddl, request.problem_pddl,
                    request.world_options_json};

  // a. The vocabulary: parsed from the domain, or (for worlds with a built-in domain) taken
  // from the simulator's compiled problem, or, without a problem, from the built-in domain the
  // simulator publishes.
  std::optional<pddl::Domain> domain;
  Vocabulary vocabulary;
  std::optional<ResetResult> reset;  // of the original problem, when one was needed
  if (!request.domain_pddl.empty()) {
    SYM_ASSIGN_OR_RETURN(pddl::Domain parsed, pddl::ParseDomain(request.domain_pddl, "domain"));
    domain = std::move(parsed);
    vocabulary = domain->vocabulary();
  } else if (!request.problem_pddl.empty()) {
    SYM_ASSIGN_OR_RETURN(ResetResult r,
                         simulator_.Reset(original, request.ground_observation, call));
    vocabulary = r.info.vocabulary;
    reset = std::move(r);
  } else {
    SYM_ASSIGN_OR_RETURN(std::string builtin, simulator_.BuiltinDomain(request.world, call));
    if (builtin.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("domain_pddl is required: world '", request.world,
                       "' has no built-in domain (ListWorlds shows which worlds have one)"));
    }
    SYM_ASSIGN_OR_RETURN(pddl::Domain parsed, pddl::ParseDomain(builtin, "built-in domain"));
    vocabulary = parsed.vocabulary();
  }

  // b. The start.
  if (cancelled()) return result;
  GroundedProblem problem;
  if (!request.problem_pddl.empty() && request.ground_observation) {
    if (!reset) {
      SYM_ASSIGN_OR_RETURN(ResetResult r, simulator_.Reset(original, /*render=*/true, call));
      reset = std::move(r);
    }
    if (!reset->observation) {
      return absl::FailedPreconditionError(
          absl::StrCat("world '", request.world, "' returned no observation of the scene"));
    }
    SYM_ASSIGN_OR_RETURN(GroundedState grounded,
                         grounder_.GroundState(vocabulary, *reset->observation, call));
    result.grounding += grounded.usage;
    problem.name = reset->info.problem_name.empty() ? "grounded" : reset->info.problem_name;
    problem.objects = std::move(grounded.objects);
    problem.init = std::move(grounded.atoms);
    problem.goal = reset->info.GoalAtoms();
    problem.has_default_goal = true;
    problem.observation = reset->observation;
  } else if (!request.problem_pddl.empty()) {
    if (domain) {
      SYM_ASSIGN_OR_RETURN(pddl::Problem parsed,
                           pddl::ParseProblem(request.problem_pddl, *domain, "problem"));
      problem.name = parsed.name;
      problem.objects = parsed.objects;
      problem.init = parsed.init;
      std::optional<std::vector<Atom>> literals = parsed.GoalLiterals();
      if (literals) {
        problem.goal = std::move(*literals);
        problem.has_default_goal = true;
      }
    }
    if (!problem.has_default_goal) {
      // A built-in domain, or a goal that is not a conjunction of literals: the simulator's
      // compiled goal (always literals over the atom space) stands in.
      if (!reset) {
        SYM_ASSIGN_OR_RETURN(ResetResult r, simulator_.Reset(original, false, call));
        reset = std::move(r);
      }
      if (!domain) {
        problem.name = reset->info.problem_name;
        problem.objects = reset->info.objects;
        problem.init = reset->info.AtomsOf(reset->info.initial.view());
      }
      problem.goal = reset->info.GoalAtoms();
      problem.has_default_goal = true;
    }
  } else if (request.observation) {
    SYM_ASSIGN_OR_RETURN(GroundedState grounded,
                         grounder_.GroundState(vocabulary, *request.observation, call));
    result.grounding += grounded.usage;
    problem.objects = std::move(grounded.objects);
    problem.init = std::move(grounded.atoms);
    problem.observation = request.observation;
  } else {
    problem.objects = request.objects;
    problem.init = request.init;
  }
  SYM_ASSIGN_OR_RETURN(problem.objects, CleanObjects(vocabulary, problem.objects));
  SYM_ASSIGN_OR_RETURN(problem.init, CleanInit(vocabulary, problem.objects, problem.init));

  // The goal.
  if (cancelled()) return result;
  std::vector<Atom> goal;
  if (!request.goal.empty()) {
    goal = request.goal;
  } else if (!request.goal_text.empty()) {
    SYM_ASSIGN_OR_RETURN(GroundedGoal grounded,
                         grounder_.GroundGoal(vocabulary, problem.objects, request.goal_text,
                                              problem.observation.value_or(Observation{}), call));
    result.grounding += grounded.usage;
    if (grounded.literals.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("the goal text grounded to no literals: \"", request.goal_text, "\""));
    }
    goal = std::move(grounded.literals);
  } else if (problem.has_default_goal) {
    goal = problem.goal;
  } else {
    return absl::InvalidArgumentError(
        "no goal: give goal literals or goal text (an observation carries no goal)");
  }
  SYM_ASSIGN_OR_RETURN(goal, CleanGoal(vocabulary, problem.objects, goal));

  // c. The grounded problem, compiled by the simulator: the search runs on this task.
  result.objects = problem.objects;
  result.init = problem.init;
  result.goal = goal;
  result.problem_pddl =
      pddl::WriteProblem(vocabulary.domain_name, problem.name, problem.objects, problem.init, goal);
  const TaskSpec spec{request.world, request.domain_pddl, result.problem_pddl,
                      request.world_options_json};
  if (cancelled()) return result;
  SYM_ASSIGN_OR_RETURN(ResetResult compiled, simulator_.Reset(spec, false, call));
  const TaskInfo& info = compiled.info;
  if (info.actions.empty()) {
    result.warnings.push_back(absl::StrCat(
        "the task has no ground actions: no action of the domain applies to these objects in "
        "world '",
        request.world,
        "'. Does the domain fit the world (a built-in world simulates "
        "its own actions, named as in its domain: see ListWorlds) and do the object types "
        "match the action parameters?"));
  }

  // d. Search through the simulator's successors.
  SYM_ASSIGN_OR_RETURN(std::unique_ptr<SuccessorGenerator> successors,
                       simulator_.Successors(spec, call, control.cancel));
  SYM_ASSIGN_OR_RETURN(SearchResult search, RunSearch(request.engine, request.engine_options, info,
                                                      *successors, LeavingTimeToAnswer(control)));
  result.outcome = search.outcome;
  result.stats = search.stats;
  result.improvements = std::move(search.improvements);
  result.proven_optimal = search.proven_optimal;

  // e, f. Replay the plan step by step; only a replay that reaches the goal validates it.
  if (search.outcome == SearchOutcome::kSolved) {
    bool valid = true;
    State state = info.initial;
    for (ActionId id : search.plan) {
      if (id >= info.actions.size()) {  // an engine bug; the plan cannot even be named
        valid = false;
        break;
      }
      result.plan.push_back(info.actions[id]);
      if (!valid) continue;  // keep naming the rest of the plan for the report
      if (control.cancel != nullptr && control.cancel->cancelled()) {
        valid = false;  // not replayed to the end: not validated
        continue;
      }
      SYM_ASSIGN_OR_RETURN(std::optional<State> next, simulator_.Step(spec, state, id, call));
      if (!next) {
        valid = false;
        continue;
      }
      state = std::move(*next);
      if (request.include_trajectory) result.trajectory.push_back(info.AtomsOf(state.view()));
    }
    result.validated = valid && info.IsGoal(state.view());
  }
  result.total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace symbolizer
