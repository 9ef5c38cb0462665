#include "core/task/task.h"

#include "absl/hash/hash.h"
#include "absl/strings/str_cat.h"

namespace symbolizer {

std::vector<AtomId> State::TrueAtoms() const {
  std::vector<AtomId> out;
  for (size_t w = 0; w < bits.size(); ++w) {
    for (uint64_t word = bits[w]; word != 0; word &= word - 1) {
      out.push_back(static_cast<AtomId>(w * 64 + __builtin_ctzll(word)));
    }
  }
  return out;
}

uint64_t TaskSpec::Fingerprint() const {
  // absl::Hash is salted per process; the cache key only needs to be stable within one process.
  return absl::HashOf(world, domain_pddl, problem_pddl, options_json);
}

void TaskInfo::BuildIndex() {
  atom_index_.clear();
  action_index_.clear();
  for (AtomId i = 0; i < atoms.size(); ++i) atom_index_.emplace(atoms[i], i);
  for (ActionId i = 0; i < actions.size(); ++i) action_index_.emplace(actions[i], i);
}

std::optional<AtomId> TaskInfo::FindAtom(const Atom& positive_atom) const {
  auto it = atom_index_.find(positive_atom);
  if (it == atom_index_.end()) return std::nullopt;
  return it->second;
}

std::optional<ActionId> TaskInfo::FindAction(const GroundAction& action) const {
  auto it = action_index_.find(action);
  if (it == action_index_.end()) return std::nullopt;
  return it->second;
}

std::vector<Atom> TaskInfo::AtomsOf(StateView state) const {
  std::vector<Atom> out;
  for (AtomId i = 0; i < atoms.size(); ++i) {
    if (state.Has(i)) out.push_back(atoms[i]);
  }
  return out;
}

absl::StatusOr<State> TaskInfo::StateFromAtoms(const std::vector<Atom>& named) const {
  State state(atoms.size());
  for (const Atom& a : named) {
    std::optional<AtomId> id = FindAtom(a.Positive());
    if (!id) {
      return absl::InvalidArgumentError(
          absl::StrCat("atom ", a.ToString(), " is not in the task's atom space"));
    }
    state.Set(*id, !a.negated);
  }
  return state;
}

std::vector<Atom> TaskInfo::GoalAtoms() const {
  std::vector<Atom> out;
  for (const GoalLiteral& g : goal) {
    Atom a = atoms[g.atom];
    a.negated = !g.positive;
    out.push_back(std::move(a));
  }
  return out;
}

int TaskInfo::UnsatisfiedGoals(StateView state) const {
  int n = 0;
  for (const GoalLiteral& g : goal) n += state.Has(g.atom) != g.positive;
  return n;
}

}  // namespace symbolizer
