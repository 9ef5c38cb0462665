// The generic PDDL world: any PDDL domain plus problem becomes a simulator, as in PDDLGym. A
// PddlTask is the grounded task behind the WorldTask interface (legal actions and successors
// from the grounded model, a deterministic English text observation). The sprite, ViPlan and
// physics worlds wrap it for their symbolic core.
#ifndef SYMBOLIZER_SIM_PDDL_PDDL_WORLD_H_
#define SYMBOLIZER_SIM_PDDL_PDDL_WORLD_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/pddl/grounded_task.h"
#include "core/pddl/pddl.h"
#include "sim/world/world.h"

namespace symbolizer::sim {

// Options of the "pddl" world (and of the worlds built on it), read from TaskSpec::options_json
// against PddlWorldOptionSchema() by World::Compile.
struct PddlWorldOptions {
  // Atom space = every type-consistent atom of the fluent predicates, not only reachable ones.
  bool all_atoms = false;

  static OptionSchema Schema();
  static PddlWorldOptions From(const Options& options);
};

class PddlTask final : public WorldTask {  // immutable, thread-safe
 public:
  // Compiles `spec` as world "pddl" does (options from spec.options_json). Errors name the
  // sources "domain" and "problem" with line and column. Parsing and grounding poll
  // `budget.stop` and respect `budget.limits` (see World::Compile).
  static absl::StatusOr<std::shared_ptr<const PddlTask>> Compile(const TaskSpec& spec,
                                                                 const CompileBudget& budget = {});
  // The same with options already read (spec.options_json is not looked at), and the sources
  // named as given (e.g. file paths).
  static absl::StatusOr<std::shared_ptr<const PddlTask>> Compile(
      const TaskSpec& spec, absl::string_view domain_source, absl::string_view problem_source,
      const PddlWorldOptions& options = {}, const CompileBudget& budget = {});
  // For a world with a built-in domain: `spec` compiled with `builtin_domain` when it names none,
  // its options read as world "pddl" reads them (sources "domain" and "problem").
  static absl::StatusOr<std::shared_ptr<const PddlTask>> CompileWithBuiltinDomain(
      const TaskSpec& spec, absl::string_view builtin_domain, const Options& options,
      const CompileBudget& budget);
  // From an already parsed domain and problem (wrapping worlds that edit the problem first).
  static absl::StatusOr<std::shared_ptr<const PddlTask>> FromParsed(
      pddl::Domain domain, pddl::Problem problem, const PddlWorldOptions& options = {},
      const CompileBudget& budget = {});

  const pddl::Domain& domain() const { return domain_; }
  const pddl::Problem& problem() const { return problem_; }
  const pddl::GroundedTask& grounded() const { return grounded_; }

  // TaskInfo: vocabulary, objects, atom space, action space, goal, initial state (bits only;
  // snapshot empty), BuildIndex() called.
  const TaskInfo& info() const override { return info_; }
  absl::Status Expand(absl::Span<const StateView> states, ExpandResult& out) const override;
  absl::StatusOr<std::optional<State>> Step(StateView state, ActionId action) const override;
  // A deterministic English description ("Objects: ... Facts: ... Goal: ..."), mime_type empty,
  // with `truth` = {objects, atoms that hold, goal literals}.
  absl::StatusOr<Observation> Render(StateView state, const RenderOptions& options) const override;

  // OK when `state` has the task's word count; INVALID_ARGUMENT otherwise.
  absl::Status CheckState(StateView state) const;
  // Precondition test (state assumed well-formed, action in range).
  bool Applicable(StateView state, ActionId action) const {
    return grounded_.Applicable(state.bits, action);
  }
  // Applicable actions, ascending (state assumed well-formed).
  std::vector<ActionId> ApplicableActions(StateView state) const;
  // The text part of Render.
  std::string Describe(StateView state) const;

  // Construction goes through Compile/FromParsed; the key keeps the constructor private.
  class Key {
   private:
    Key() = default;
    friend class PddlTask;
  };
  PddlTask(Key, pddl::Domain domain, pddl::Problem problem, pddl::GroundedTask grounded,
           TaskInfo info)
      : domain_(std::move(domain)),
        problem_(std::move(problem)),
        grounded_(std::move(grounded)),
        info_(std::move(info)) {}

 private:
  pddl::Domain domain_;
  pddl::Problem problem_;
  pddl::GroundedTask grounded_;
  TaskInfo info_;
};

// Base of the worlds that wrap a PddlTask for their dynamics (sprite, ViPlan): legal actions,
// successors and ground truth come from the PDDL model unchanged; subclasses add Render.
class WrappedPddlTask : public WorldTask {
 public:
  explicit WrappedPddlTask(std::shared_ptr<const PddlTask> pddl) : pddl_(std::move(pddl)) {}
  const TaskInfo& info() const override { return pddl_->info(); }
  absl::Status Expand(absl::Span<const StateView> states, ExpandResult& out) const override {
    return pddl_->Expand(states, out);
  }
  absl::StatusOr<std::optional<State>> Step(StateView state, ActionId action) const override {
    return pddl_->Step(state, action);
  }
  std::vector<Atom> GroundTruth(StateView state) const override {
    return pddl_->GroundTruth(state);
  }

 protected:
  // {objects, atoms that hold, goal literals} for an observation of `state`.
  symbolizer::GroundTruth Truth(StateView state) const;

  std::shared_ptr<const PddlTask> pddl_;
};

// The "pddl" world: compiles any spec with a domain and a problem.
class PddlWorld final : public World {
 public:
  OptionSchema options() const override { return PddlWorldOptions::Schema(); }

 private:
  absl::StatusOr<std::shared_ptr<const WorldTask>> DoCompile(
      const TaskSpec& spec, const Options& options, const CompileBudget& budget) const override;
};

// Small example tasks (sim/data/pddl/): a 4-block blocksworld, a 3-disk hanoi, a 3-block
// ViPlan-style column world with conditional effects.
std::vector<TaskSpec> PddlWorldExamples();

// Registers world "pddl".
void RegisterPddlWorlds(WorldRegistry& registry);

}  // namespace symbolizer::sim

#endif  // SYMBOLIZER_SIM_PDDL_PDDL_WORLD_H_
