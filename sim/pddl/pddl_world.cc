#include "sim/pddl/pddl_world.h"

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/util/status_macros.h"
#include "sim/sym_sim_data.h"

namespace symbolizer::sim {

OptionSchema PddlWorldOptions::Schema() {
  return {BoolOption("all_atoms", false,
                     "atom space: every type-consistent atom of the fluent predicates, not only "
                     "the reachable ones")};
}

PddlWorldOptions PddlWorldOptions::From(const Options& options) {
  PddlWorldOptions out;
  out.all_atoms = options.Bool("all_atoms");
  return out;
}

absl::StatusOr<std::shared_ptr<const PddlTask>> PddlTask::Compile(const TaskSpec& spec,
                                                                  const CompileBudget& budget) {
  SYM_ASSIGN_OR_RETURN(std::shared_ptr<const WorldTask> task, PddlWorld().Compile(spec, budget));
  return std::static_pointer_cast<const PddlTask>(std::move(task));
}

absl::StatusOr<std::shared_ptr<const PddlTask>> PddlTask::CompileWithBuiltinDomain(
    const TaskSpec& spec, absl::string_view builtin_domain, const Options& options,
    const CompileBudget& budget) {
  if (!spec.domain_pddl.empty()) {
    return Compile(spec, "domain", "problem", PddlWorldOptions::From(options), budget);
  }
  TaskSpec with_domain = spec;
  with_domain.domain_pddl = std::string(builtin_domain);
  return Compile(with_domain, "domain", "problem", PddlWorldOptions::From(options), budget);
}

absl::StatusOr<std::shared_ptr<const PddlTask>> PddlTask::Compile(const TaskSpec& spec,
                                                                  absl::string_view domain_source,
                                                                  absl::string_view problem_source,
                                                                  const PddlWorldOptions& options,
                                                                  const CompileBudget& budget) {
  if (spec.domain_pddl.empty()) {
    return absl::InvalidArgumentError("the pddl world needs a domain (domain_pddl is empty)");
  }
  if (spec.problem_pddl.empty()) {
    return absl::InvalidArgumentError("the pddl world needs a problem (problem_pddl is empty)");
  }
  SYM_ASSIGN_OR_RETURN(pddl::Domain domain, pddl::ParseDomain(spec.domain_pddl, domain_source));
  SYM_ASSIGN_OR_RETURN(pddl::Problem problem,
                       pddl::ParseProblem(spec.problem_pddl, domain, problem_source, budget.stop));
  return FromParsed(std::move(domain), std::move(problem), options, budget);
}

absl::StatusOr<std::shared_ptr<const PddlTask>> PddlTask::FromParsed(
    pddl::Domain domain, pddl::Problem problem, const PddlWorldOptions& options,
    const CompileBudget& budget) {
  pddl::GroundOptions ground_options;
  ground_options.all_type_consistent_atoms = options.all_atoms;
  ground_options.limits = budget.limits;
  ground_options.stop = budget.stop;
  SYM_ASSIGN_OR_RETURN(pddl::GroundedTask grounded, pddl::Ground(domain, problem, ground_options));
  absl::StatusOr<TaskInfo> info = pddl::MakeTaskInfo(domain, problem, grounded);
  if (!info.ok()) return absl::InvalidArgumentError(info.status().message());
  return std::make_shared<const PddlTask>(Key(), std::move(domain), std::move(problem),
                                          std::move(grounded), *std::move(info));
}

absl::Status PddlTask::CheckState(StateView state) const {
  if (state.bits.size() != grounded_.words()) {
    return absl::InvalidArgumentError(absl::StrCat("malformed state: ", state.bits.size(),
                                                   " words, the task's states have ",
                                                   grounded_.words()));
  }
  return absl::OkStatus();
}

std::vector<ActionId> PddlTask::ApplicableActions(StateView state) const {
  std::vector<ActionId> out;
  grounded_.ApplicableActions(state.bits, out);
  return out;
}

absl::Status PddlTask::Expand(absl::Span<const StateView> states, ExpandResult& out) const {
  const size_t words = grounded_.words();
  for (const StateView& s : states) SYM_RETURN_IF_ERROR(CheckState(s));
  out.Clear(words);
  // Per thread, so a search's thousands of calls a second do not each allocate it.
  thread_local std::vector<ActionId> applicable;
  for (const StateView& s : states) {
    applicable.clear();
    grounded_.ApplicableActions(s.bits, applicable);
    SYM_RETURN_IF_ERROR(out.Reserve(applicable.size()));
    size_t offset = out.bits.size();
    out.bits.resize(offset + applicable.size() * words);
    for (ActionId a : applicable) {
      out.action.push_back(a);
      grounded_.Apply(s.bits, a, out.bits.data() + offset);
      offset += words;
    }
    out.EndParent();
  }
  return absl::OkStatus();
}

absl::StatusOr<std::optional<State>> PddlTask::Step(StateView state, ActionId action) const {
  SYM_RETURN_IF_ERROR(CheckState(state));
  if (action >= grounded_.actions().size()) {
    return absl::InvalidArgumentError(absl::StrCat("action id ", action, " is outside the ",
                                                   grounded_.actions().size(), "-action space"));
  }
  if (!grounded_.Applicable(state.bits, action)) return std::optional<State>();
  State next;
  next.bits.resize(grounded_.words());
  grounded_.Apply(state.bits, action, next.bits.data());
  return std::optional<State>(std::move(next));
}

std::string PddlTask::Describe(StateView state) const {
  // Objects grouped by type, types in order of first appearance.
  std::vector<std::string> types;
  for (const Object& o : info_.objects) {
    if (std::find(types.begin(), types.end(), o.type) == types.end()) types.push_back(o.type);
  }
  std::vector<std::string> groups;
  for (const std::string& t : types) {
    std::vector<std::string> names;
    for (const Object& o : info_.objects) {
      if (o.type == t) names.push_back(o.name);
    }
    groups.push_back(absl::StrCat(absl::StrJoin(names, ", "), " (", t, ")"));
  }
  std::vector<std::string> facts;
  for (const Atom& a : info_.AtomsOf(state)) facts.push_back(a.ToString());
  std::vector<std::string> goal;
  for (const Atom& a : info_.GoalAtoms()) goal.push_back(a.ToString());
  return absl::StrCat("Objects: ", groups.empty() ? "none" : absl::StrJoin(groups, "; "), ".\n",
                      "Facts: ", facts.empty() ? "none" : absl::StrJoin(facts, ", "), ".\n",
                      "Goal: ", goal.empty() ? "none" : absl::StrJoin(goal, ", "), ".\n");
}

absl::StatusOr<Observation> PddlTask::Render(StateView state, const RenderOptions&) const {
  SYM_RETURN_IF_ERROR(CheckState(state));
  Observation obs;
  obs.text = Describe(state);
  symbolizer::GroundTruth truth;
  truth.objects = info_.objects;
  truth.atoms = info_.AtomsOf(state);
  truth.goal = info_.GoalAtoms();
  obs.truth = std::move(truth);
  return obs;
}

symbolizer::GroundTruth WrappedPddlTask::Truth(StateView state) const {
  symbolizer::GroundTruth truth;
  truth.objects = info().objects;
  truth.atoms = pddl_->GroundTruth(state);
  truth.goal = info().GoalAtoms();
  return truth;
}

absl::StatusOr<std::shared_ptr<const WorldTask>> PddlWorld::DoCompile(
    const TaskSpec& spec, const Options& options, const CompileBudget& budget) const {
  SYM_ASSIGN_OR_RETURN(
      std::shared_ptr<const PddlTask> task,
      PddlTask::Compile(spec, "domain", "problem", PddlWorldOptions::From(options), budget));
  return std::shared_ptr<const WorldTask>(std::move(task));
}

std::vector<TaskSpec> PddlWorldExamples() {
  std::vector<TaskSpec> out;
  for (const auto& [domain, problem] : std::vector<std::pair<const char*, const char*>>{
           {"blocks", "blocks-4"}, {"hanoi", "hanoi-3"}, {"columns", "columns-3"}}) {
    out.push_back(
        TaskSpec{"pddl", std::string(data::EmbeddedFile(absl::StrCat("pddl/", domain, ".pddl"))),
                 std::string(data::EmbeddedFile(absl::StrCat("pddl/", problem, ".pddl"))), "{}"});
  }
  return out;
}

void RegisterPddlWorlds(WorldRegistry& registry) {
  WorldEntry entry;
  entry.name = "pddl";
  entry.description = "any PDDL domain and problem (STRIPS, typing, ADL subset); text observations";
  entry.make = [] { return std::make_unique<PddlWorld>(); };
  entry.examples = [] { return PddlWorldExamples(); };
  registry.Register(std::move(entry));
}

}  // namespace symbolizer::sim
