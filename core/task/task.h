// What a planner knows about one task, and how a task is named on the wire.
//
// TaskSpec names a task: a world plus a PDDL domain and problem (every world takes a PDDL problem
// as its scene description). TaskInfo is what the simulator tells the planner when it compiles a
// spec: the vocabulary, the objects, the atom space (state bit i <-> atoms[i]), the action space
// (successor action id j <-> actions[j]), the goal and the initial state. It holds no action
// model: legality and effects are known only to the simulator.
#ifndef SYMBOLIZER_CORE_TASK_TASK_H_
#define SYMBOLIZER_CORE_TASK_TASK_H_

#include <optional>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "core/task/atom.h"
#include "core/task/state.h"
#include "core/task/vocabulary.h"

namespace symbolizer {

struct TaskSpec {
  std::string world;         // registered world name, e.g. "pddl", "sprite-blocks"
  std::string domain_pddl;   // domain text; worlds with a built-in domain accept it empty
  std::string problem_pddl;  // problem text: objects, init, goal
  std::string options_json;  // world options ("{}" or empty for defaults)

  // Stable content hash, the cache key of compiled tasks.
  uint64_t Fingerprint() const;
  friend bool operator==(const TaskSpec&, const TaskSpec&) = default;
};

// Default bound on a task spec's text (domain + problem + options): far above any real problem
// (200,000 objects take about 5 MB), far below what ties a worker up for a minute.
inline constexpr size_t kMaxSpecBytes = size_t{16} << 20;

// Bound on the bytes of one observation (image and text together) a request may carry: a 4K
// camera frame as PNG is about 25 MB. Bigger ones are RESOURCE_EXHAUSTED before anything holds
// a second copy.
inline constexpr size_t kMaxObservationBytes = size_t{32} << 20;

// Bound on the steps of a plan a request may carry (Validate): far above any plan a search here
// finds, far below one that takes minutes to replay and a reply of tens of megabytes.
inline constexpr size_t kMaxPlanSteps = 10'000;

// Upper bounds on one compiled task, checked while it compiles, so an oversized problem fails
// with RESOURCE_EXHAUSTED naming the limit instead of exhausting memory. 0: no bound.
struct TaskLimits {
  size_t max_objects = 100'000;
  size_t max_atoms = 2'000'000;
  size_t max_actions = 2'000'000;
};

// A goal literal over the atom space.
struct GoalLiteral {
  AtomId atom;
  bool positive = true;
  friend bool operator==(const GoalLiteral&, const GoalLiteral&) = default;
};

struct TaskInfo {
  std::string problem_name;
  Vocabulary vocabulary;
  std::vector<Object> objects;        // problem objects and domain constants
  std::vector<Atom> atoms;            // the atom space; all positive, no duplicates
  std::vector<GroundAction> actions;  // the action space, no duplicates
  std::vector<GoalLiteral> goal;
  State initial;
  // Atoms no action of the world changes, ascending (empty when the world does not say): in
  // every state reached from a start they hold as they do there. A search stores only the words
  // holding other atoms.
  std::vector<AtomId> static_atoms;
  // Disjoint sets of atoms of which at most one holds in any state the world reaches from the
  // initial state (empty when the world does not say). A search packs each group into one
  // small field; a state that breaks one costs speed, never correctness.
  std::vector<std::vector<AtomId>> mutex_groups;

  size_t words_per_state() const { return WordsForAtoms(atoms.size()); }

  // Name lookups; built by BuildIndex() (call it after filling atoms and actions).
  void BuildIndex();
  std::optional<AtomId> FindAtom(const Atom& positive_atom) const;
  std::optional<ActionId> FindAction(const GroundAction& action) const;

  // Atoms that hold in `state`, in atom-id order.
  std::vector<Atom> AtomsOf(StateView state) const;
  // A state from named atoms; INVALID_ARGUMENT for an atom outside the atom space.
  absl::StatusOr<State> StateFromAtoms(const std::vector<Atom>& atoms) const;
  // Goal literals by name.
  std::vector<Atom> GoalAtoms() const;
  // Number of goal literals `state` does not satisfy (the goal-count heuristic).
  int UnsatisfiedGoals(StateView state) const;
  bool IsGoal(StateView state) const { return UnsatisfiedGoals(state) == 0; }

 private:
  absl::flat_hash_map<Atom, AtomId> atom_index_;
  absl::flat_hash_map<GroundAction, ActionId> action_index_;
};

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_TASK_TASK_H_
