// The grounded action model of a PDDL task: the atom space (atoms reachable from init under
// relaxed, type-aware reachability, plus static atoms true in init, plus goal atoms), the action
// space (reachable ground actions in schema order, then argument order by object declaration)
// and a compact, fast successor function over packed bit states. Static predicates and equality
// are folded away at grounding time; what remains of a precondition is a list of literals plus,
// only for disjunctions and quantifiers that survive, a small residual formula. Effects follow
// PDDL semantics: conditions are evaluated on the pre-state, deletes are applied before adds.
#ifndef SYMBOLIZER_CORE_PDDL_GROUNDED_TASK_H_
#define SYMBOLIZER_CORE_PDDL_GROUNDED_TASK_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/pddl/pddl.h"
#include "core/task/state.h"
#include "core/task/task.h"
#include "core/util/deadline.h"

namespace symbolizer::pddl {

// A ground condition in negation normal form: literals, conjunctions, disjunctions, constants.
struct GroundCondition {
  enum class Kind : uint8_t { kTrue, kFalse, kLiteral, kAnd, kOr };
  Kind kind = Kind::kTrue;
  AtomId atom = 0;
  bool negated = false;  // for kLiteral
  std::vector<GroundCondition> children;

  bool Holds(absl::Span<const uint64_t> bits) const;
};

struct GroundOptions {
  // Keep every ground atom of the fluent predicates that is type-consistent, not only the
  // reachable ones (so externally produced states fit). Actions stay the reachable ones.
  bool all_type_consistent_atoms = false;
  // Grounding fails (INVALID_ARGUMENT) after this many bindings of action parameters and
  // quantified variables, instead of exhausting time and memory.
  uint64_t max_bindings = 2'000'000;
  // The same for the partial bindings of action parameters tried, those that static
  // preconditions reject included: they take no memory, but time (50 M: seconds).
  uint64_t max_binding_visits = 50'000'000;
  // Objects, atoms and actions of the task.
  TaskLimits limits;
  // Grounding stops with DEADLINE_EXCEEDED or CANCELLED when this says so.
  StopToken stop;
};

class GroundedTask {
 public:
  // Encoded literal: atom << 1 | negated.
  using Literal = uint32_t;

  const std::vector<Object>& objects() const { return objects_; }
  const std::vector<Atom>& atoms() const { return atoms_; }
  const std::vector<GroundAction>& actions() const { return actions_; }
  size_t words() const { return words_; }
  const State& initial() const { return initial_; }
  // The atoms no action adds or deletes, ascending.
  std::vector<AtomId> StaticAtoms() const;
  // Disjoint sets of atoms of which at most one holds in every state reachable from the initial
  // state (mutex_groups.cc), found within `max_checks` checks of an action against a candidate.
  std::vector<std::vector<AtomId>> MutexGroups(uint64_t max_checks = 20'000'000) const;
  // Goal literals when the goal is (or grounds to) a conjunction of literals.
  const std::optional<std::vector<GoalLiteral>>& goal_literals() const { return goal_literals_; }
  // The goal test for any goal formula.
  bool IsGoal(absl::Span<const uint64_t> bits) const { return goal_.Holds(bits); }
  const GroundCondition& goal() const { return goal_; }

  std::optional<AtomId> FindAtom(const Atom& positive_atom) const;
  std::optional<ActionId> FindAction(const GroundAction& action) const;

  // Precondition test; `bits` must have words() words and `a` < actions().size().
  bool Applicable(absl::Span<const uint64_t> bits, ActionId a) const;
  // Writes the successor of applying `a` (assumed applicable) to `parent` into `out`
  // (words() words; must not alias `parent`).
  void Apply(absl::Span<const uint64_t> parent, ActionId a, uint64_t* out) const;
  // Appends the applicable actions of `bits`, ascending.
  void ApplicableActions(absl::Span<const uint64_t> bits, std::vector<ActionId>& out) const;

  // Human-readable precondition of an action: its literals plus a residual marker, for messages.
  std::vector<Atom> PreconditionLiterals(ActionId a) const;
  bool HasResidualPrecondition(ActionId a) const { return ops_[a].residual >= 0; }
  std::string DescribeUnmet(absl::Span<const uint64_t> bits, ActionId a) const;
  size_t num_conditional_effects() const { return cond_effects_.size(); }

 private:
  friend class Grounder;

  struct Op {
    uint32_t pre_begin = 0, pre_end = 0;  // into lits_
    uint32_t add_begin = 0, add_end = 0;  // into effect_atoms_
    uint32_t del_begin = 0, del_end = 0;
    uint32_t ce_begin = 0, ce_end = 0;  // into cond_effects_
    int32_t residual = -1;              // into residuals_
  };
  struct CondEffect {
    uint32_t cond_begin = 0, cond_end = 0;  // into lits_
    int32_t residual = -1;
    uint32_t add_begin = 0, add_end = 0;
    uint32_t del_begin = 0, del_end = 0;
  };

  bool LiteralsHold(absl::Span<const uint64_t> bits, uint32_t begin, uint32_t end) const {
    for (uint32_t i = begin; i < end; ++i) {
      Literal l = lits_[i];
      AtomId atom = l >> 1;
      if (((bits[atom >> 6] >> (atom & 63)) & 1u) == (l & 1u)) return false;
    }
    return true;
  }
  bool EffectFires(absl::Span<const uint64_t> bits, const CondEffect& ce) const {
    return LiteralsHold(bits, ce.cond_begin, ce.cond_end) &&
           (ce.residual < 0 || residuals_[ce.residual].Holds(bits));
  }
  void BuildTriggers();

  std::vector<Object> objects_;
  std::vector<Atom> atoms_;
  std::vector<GroundAction> actions_;
  size_t words_ = 0;
  State initial_;
  GroundCondition goal_;
  std::optional<std::vector<GoalLiteral>> goal_literals_;

  std::vector<Op> ops_;
  std::vector<CondEffect> cond_effects_;
  std::vector<Literal> lits_;
  std::vector<AtomId> effect_atoms_;
  std::vector<GroundCondition> residuals_;

  // Successor generation index: every action with a positive precondition is listed under one
  // of its positive precondition atoms (the one fewest actions need), so only actions whose
  // trigger atom holds are tested. Actions without positive preconditions are always tested.
  std::vector<uint32_t> trigger_begin_;  // per atom, into trigger_ops_; size atoms+1
  std::vector<ActionId> trigger_ops_;
  std::vector<ActionId> untriggered_ops_;
  // The words holding at least one trigger atom, with a mask of those atoms: the scan skips
  // the rest (PDDLGym's static action literals are thousands of true atoms that trigger nothing).
  std::vector<uint32_t> trigger_words_;
  std::vector<uint64_t> trigger_masks_;

  absl::flat_hash_map<Atom, AtomId> atom_index_;
  absl::flat_hash_map<GroundAction, ActionId> action_index_;
};

// Grounds `problem` over `domain`. INVALID_ARGUMENT for init or goal atoms that do not fit the
// vocabulary (the parser normally catches these first).
absl::StatusOr<GroundedTask> Ground(const Domain& domain, const Problem& problem,
                                    const GroundOptions& options = {});

// The TaskInfo of a grounded task (vocabulary, objects, atom and action spaces, goal, initial
// state), with BuildIndex() called. FAILED_PRECONDITION when the goal is not a conjunction of
// literals (TaskInfo cannot express it).
absl::StatusOr<TaskInfo> MakeTaskInfo(const Domain& domain, const Problem& problem,
                                      const GroundedTask& task);

}  // namespace symbolizer::pddl

#endif  // SYMBOLIZER_CORE_PDDL_GROUNDED_TASK_H_
