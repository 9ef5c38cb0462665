// The World interface and its registry. A World compiles a TaskSpec (a PDDL problem as scene
// description, plus options in TaskSpec::options_json that the world declares as an
// OptionSchema) into an immutable WorldTask. A WorldTask is pure and reentrant: a state travels
// with every call, so any thread or any simulator replica can serve any request, and the same
// input always gives the same bytes.
#ifndef SYMBOLIZER_SIM_WORLD_WORLD_H_
#define SYMBOLIZER_SIM_WORLD_WORLD_H_

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/registry/registry.h"
#include "core/successor/successor_generator.h"
#include "core/task/observation.h"
#include "core/task/task.h"
#include "core/util/deadline.h"

namespace symbolizer::sim {

struct RenderOptions {
  int width = 0;  // 0: the world's default size
  int height = 0;
  std::string format = "png";  // "png" or "jpeg"
};

// One compiled task. Every method is const and safe to call from many threads at once.
class WorldTask {
 public:
  virtual ~WorldTask() = default;
  virtual const TaskInfo& info() const = 0;
  // Legal actions and successors of each state (see SuccessorGenerator::Expand).
  virtual absl::Status Expand(absl::Span<const StateView> states, ExpandResult& out) const = 0;
  // The successor, or nullopt when the action is not applicable (or physically fails).
  // INVALID_ARGUMENT for an action id outside the action space or a malformed state.
  virtual absl::StatusOr<std::optional<State>> Step(StateView state, ActionId action) const = 0;
  // The atoms that hold, as the world measures them (for physics worlds: read from geometry).
  virtual std::vector<Atom> GroundTruth(StateView state) const { return info().AtomsOf(state); }
  // An observation of the state: an image for visual worlds, a text description otherwise.
  // Carries the ground truth (for the oracle grounder). UNIMPLEMENTED for worlds without a view.
  virtual absl::StatusOr<Observation> Render(StateView state,
                                             const RenderOptions& options) const = 0;
  // The problem as PDDL with the :init the world actually starts from, when the world completes
  // the spec's :init (viplan-household); empty when it starts from the :init as given.
  virtual std::string CompletedProblemPddl() const { return ""; }
};

// Whether `plan` replays from the task's initial state with Step and ends in a goal state.
inline bool PlanReachesGoal(const WorldTask& task, const std::vector<ActionId>& plan) {
  State s = task.info().initial;
  for (ActionId a : plan) {
    absl::StatusOr<std::optional<State>> next = task.Step(s.view(), a);
    if (!next.ok() || !next->has_value()) return false;
    s = std::move(**next);
  }
  return task.info().IsGoal(s.view());
}

// What one compilation may cost: the call's stop token (deadline, cancellation), polled while
// parsing and grounding, and the size limits of the compiled task.
struct CompileBudget {
  StopToken stop;
  TaskLimits limits;
};

class World {
 public:
  virtual ~World() = default;
  // Reads spec.options_json against options() (the one reader of world options), then compiles.
  // INVALID_ARGUMENT for an option the world does not declare or a value it does not accept
  // (naming the world, the option and what it accepts), and (with file, line and column for PDDL
  // errors) for specs the world cannot realise; RESOURCE_EXHAUSTED for a task beyond
  // `budget.limits`; DEADLINE_EXCEEDED or CANCELLED when `budget.stop` says so mid-way.
  absl::StatusOr<std::shared_ptr<const WorldTask>> Compile(const TaskSpec& spec,
                                                           const CompileBudget& budget = {}) const;
  // What TaskSpec::options_json may set (listed by `symbolizer worlds` and ListWorlds).
  virtual OptionSchema options() const { return {}; }
  // The PDDL domain compiled when the spec's domain is empty (published by ListWorlds, and what
  // a planner grounds against when a request names the world but no domain); empty when the
  // world has none and a spec must bring its own.
  virtual absl::string_view BuiltinDomain() const { return {}; }

 private:
  // `options` holds every option of options(), read from the spec (or defaulted).
  virtual absl::StatusOr<std::shared_ptr<const WorldTask>> DoCompile(
      const TaskSpec& spec, const Options& options, const CompileBudget& budget) const = 0;
};

struct WorldEntry {
  std::string name;
  std::string description;  // one line, shown by `symbolizer worlds`; options are listed apart
  std::function<std::unique_ptr<World>()> make;
  // Small example tasks this world can compile (used by the conformance suite, bench_sim,
  // `symbolizer worlds` and the evaluation). Domain and problem texts are filled in.
  std::function<std::vector<TaskSpec>()> examples;
  // The world's options (World::options()); filled in by WorldRegistry::Register.
  OptionSchema options = {};
  // The world's built-in domain (World::BuiltinDomain()); filled in by WorldRegistry::Register.
  std::string domain_pddl = {};
};

// Name -> world, on the component registry (Registry<World>). Filled by explicit registration
// calls, never by static initialisers.
class WorldRegistry {
 public:
  WorldRegistry();
  // A second world of the same name is a programming error and aborts.
  void Register(WorldEntry entry);
  // NOT_FOUND naming the known worlds.
  absl::StatusOr<const World*> Find(absl::string_view name) const;
  // Sorted by name.
  std::vector<const WorldEntry*> List() const;
  // The same worlds as registry entries (name, doc, option schema, factory).
  const Registry<World>& components() const { return components_; }

 private:
  struct Registered {
    WorldEntry entry;
    std::unique_ptr<World> world;  // the one instance Find hands out
  };
  Registry<World> components_;
  std::map<std::string, Registered, std::less<>> worlds_;
};

// Registers every world this build has (sim/worlds.cc).
void RegisterBuiltinWorlds(WorldRegistry& registry);

}  // namespace symbolizer::sim

#endif  // SYMBOLIZER_SIM_WORLD_WORLD_H_
