// Mutex groups of a ground task: sets of fluent atoms of which at most one holds in every state
// reachable from the initial state, found the way Fast Downward's invariant synthesis does it
// (Helmert 2009) but on the ground actions, where checking a candidate is exact and simple.
//
// A candidate G is an invariant when every action that adds an atom c of G adds no other atom
// of G and either needs c already or needs and deletes another atom of G: then an action never
// raises the number of G's atoms that hold. With at most one in the initial state, there is at
// most one in every reachable state. Candidates start as the atoms of one predicate that agree
// on all arguments but one (on(a, *), on(*, b), holding(*)); an action that breaks one (stack(a,
// y) adds on(a, y) and deletes no on(a, *)) is repaired by adding an atom it needs and deletes
// (holding(a)), trying first the atom that repairs the most actions, depth first, within a
// budget. The groups found are then cut into disjoint ones, largest first, as a state packing
// needs them.
#include <algorithm>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/pddl/grounded_task.h"

namespace symbolizer::pddl {
namespace {

// The ground actions as atom lists, indexed for the checks.
struct Actions {
  std::vector<std::vector<AtomId>> needs_and_deletes;  // positive precondition atoms deleted
  std::vector<std::vector<AtomId>> needs;              // positive precondition atoms, sorted
  std::vector<std::vector<AtomId>> adds;
  std::vector<std::vector<uint32_t>> adders;  // per atom, the actions adding it
};

class Synthesis {
 public:
  Synthesis(const Actions& actions, const std::vector<char>& candidate, const State& initial,
            size_t atoms, uint64_t budget)
      : a_(actions), candidate_(candidate), initial_(initial), member_(atoms, 0), budget_(budget) {}

  // The invariant grown from `seed`, or empty.
  std::vector<AtomId> Grow(const std::vector<AtomId>& seed) {
    group_.clear();
    nodes_ = 0;
    for (AtomId c : seed) Add(c);
    std::vector<AtomId> out;
    if (InitialCount() <= 1 && Search()) out = group_;
    for (AtomId c : group_) member_[c] = 0;
    std::sort(out.begin(), out.end());
    return out;
  }
  bool exhausted() const { return budget_ == 0; }

 private:
  static constexpr int kMaxNodes = 64;  // candidates tried per seed

  void Add(AtomId c) {
    member_[c] = 1;
    group_.push_back(c);
  }
  void RemoveLast() {
    member_[group_.back()] = 0;
    group_.pop_back();
  }
  size_t InitialCount() const {
    size_t n = 0;
    for (AtomId c : group_) n += initial_.Has(c);
    return n;
  }

  // True when the current group is an invariant or can be grown into one (left in group_).
  bool Search() {
    if (++nodes_ > kMaxNodes || budget_ == 0) return false;
    // The actions that could raise the count: any adding two atoms ends the candidate.
    std::vector<uint32_t> broken;
    for (size_t i = 0; i < group_.size(); ++i) {
      const AtomId c = group_[i];
      for (uint32_t op : a_.adders[c]) {
        if (budget_ == 0) return false;
        --budget_;
        size_t added = 0;
        for (AtomId x : a_.adds[op]) added += member_[x];
        if (added > 1) return false;
        if (std::binary_search(a_.needs[op].begin(), a_.needs[op].end(), c)) continue;
        bool balanced = false;
        for (AtomId d : a_.needs_and_deletes[op]) balanced = balanced || (member_[d] && d != c);
        if (!balanced) broken.push_back(op);
      }
    }
    if (broken.empty()) return true;
    // Repairs of the first broken action, those repairing most broken actions first.
    std::vector<std::pair<int, AtomId>> repairs;
    for (AtomId d : a_.needs_and_deletes[broken.front()]) {
      if (member_[d] || !candidate_[d]) continue;
      int repaired = 0;
      for (uint32_t op : broken) {
        const std::vector<AtomId>& nd = a_.needs_and_deletes[op];
        repaired += std::find(nd.begin(), nd.end(), d) != nd.end();
      }
      repairs.push_back({-repaired, d});
    }
    std::sort(repairs.begin(), repairs.end());
    for (const auto& [score, d] : repairs) {
      Add(d);
      if (InitialCount() <= 1 && Search()) return true;
      RemoveLast();
      if (nodes_ > kMaxNodes || budget_ == 0) return false;
    }
    return false;
  }

  const Actions& a_;
  const std::vector<char>& candidate_;
  const State& initial_;
  std::vector<char> member_;
  std::vector<AtomId> group_;
  int nodes_ = 0;
  uint64_t budget_;  // action checks left, over all seeds
};

}  // namespace

std::vector<std::vector<AtomId>> GroundedTask::MutexGroups(uint64_t max_checks) const {
  const size_t n = atoms_.size();
  // Candidates: atoms some action changes, none only conditionally adds (a conditional effect's
  // add is not checked, so its atoms stay out of groups).
  std::vector<char> candidate(n, 0);
  for (const Op& op : ops_) {
    for (uint32_t i = op.add_begin; i < op.del_end; ++i) candidate[effect_atoms_[i]] = 1;
  }
  for (const CondEffect& ce : cond_effects_) {
    for (uint32_t i = ce.add_begin; i < ce.add_end; ++i) candidate[effect_atoms_[i]] = 0;
  }
  Actions a;
  a.needs.resize(ops_.size());
  a.needs_and_deletes.resize(ops_.size());
  a.adds.resize(ops_.size());
  a.adders.resize(n);
  for (uint32_t o = 0; o < ops_.size(); ++o) {
    const Op& op = ops_[o];
    for (uint32_t i = op.pre_begin; i < op.pre_end; ++i) {
      if ((lits_[i] & 1u) == 0) a.needs[o].push_back(lits_[i] >> 1);
    }
    std::sort(a.needs[o].begin(), a.needs[o].end());
    for (uint32_t i = op.del_begin; i < op.del_end; ++i) {
      const AtomId d = effect_atoms_[i];
      if (std::binary_search(a.needs[o].begin(), a.needs[o].end(), d)) {
        a.needs_and_deletes[o].push_back(d);
      }
    }
    for (uint32_t i = op.add_begin; i < op.add_end; ++i) {
      a.adds[o].push_back(effect_atoms_[i]);
      a.adders[effect_atoms_[i]].push_back(o);
    }
  }
  // Seeds: candidate atoms of one predicate agreeing on all arguments but one, in order of first
  // appearance (deterministic).
  absl::flat_hash_map<std::string, size_t> seed_index;
  std::vector<std::vector<AtomId>> seeds;
  for (AtomId c = 0; c < n; ++c) {
    if (!candidate[c]) continue;
    const Atom& atom = atoms_[c];
    for (size_t i = 0; i < atom.args.size(); ++i) {
      std::vector<std::string> rest = atom.args;
      rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(i));
      auto [it, fresh] = seed_index.try_emplace(
          absl::StrCat(atom.predicate, "/", i, "/", absl::StrJoin(rest, " ")), seeds.size());
      if (fresh) seeds.emplace_back();
      seeds[it->second].push_back(c);
    }
  }
  Synthesis synthesis(a, candidate, initial_, n, max_checks);
  std::vector<std::vector<AtomId>> found;
  absl::flat_hash_set<std::vector<AtomId>> seen;
  std::vector<char> in_found(n, 0);
  for (const std::vector<AtomId>& seed : seeds) {
    if (synthesis.exhausted()) break;
    // A seed whose atoms are all in groups found already adds little.
    if (std::all_of(seed.begin(), seed.end(), [&](AtomId c) { return in_found[c] != 0; })) {
      continue;
    }
    std::vector<AtomId> g = synthesis.Grow(seed);
    if (g.size() < 2 || !seen.insert(g).second) continue;
    for (AtomId c : g) in_found[c] = 1;
    found.push_back(std::move(g));
  }
  // Disjoint groups, greedily: the group with the most atoms not yet taken first (a priority
  // queue whose counts are refreshed when they come up).
  std::vector<char> taken(n, 0);
  auto untaken = [&](size_t i) {
    size_t k = 0;
    for (AtomId c : found[i]) k += !taken[c];
    return k;
  };
  std::priority_queue<std::pair<size_t, size_t>> queue;  // (untaken atoms, -index order)
  for (size_t i = 0; i < found.size(); ++i) queue.push({found[i].size(), found.size() - i});
  std::vector<std::vector<AtomId>> groups;
  while (!queue.empty()) {
    const auto [count, order] = queue.top();
    queue.pop();
    const size_t i = found.size() - order;
    const size_t now = untaken(i);
    if (now < 2) continue;
    if (now < count) {
      queue.push({now, order});
      continue;
    }
    std::vector<AtomId>& g = groups.emplace_back();
    for (AtomId c : found[i]) {
      if (!taken[c]) g.push_back(c);
      taken[c] = 1;
    }
  }
  return groups;
}

}  // namespace symbolizer::pddl
