#include "core/pddl/grounded_task.h"

#include <algorithm>
#include <cstring>
#include <utility>

#include "absl/container/inlined_vector.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/util/status_macros.h"

namespace symbolizer::pddl {

bool GroundCondition::Holds(absl::Span<const uint64_t> bits) const {
  switch (kind) {
    case Kind::kTrue:
      return true;
    case Kind::kFalse:
      return false;
    case Kind::kLiteral:
      return TestBit(bits, atom) != negated;
    case Kind::kAnd:
      for (const GroundCondition& c : children) {
        if (!c.Holds(bits)) return false;
      }
      return true;
    case Kind::kOr:
      for (const GroundCondition& c : children) {
        if (c.Holds(bits)) return true;
      }
      return false;
  }
  return false;
}

namespace {

using Kind = GroundCondition::Kind;

GroundCondition Const(bool value) {
  GroundCondition c;
  c.kind = value ? Kind::kTrue : Kind::kFalse;
  return c;
}

GroundCondition Lit(AtomId atom, bool negated) {
  GroundCondition c;
  c.kind = Kind::kLiteral;
  c.atom = atom;
  c.negated = negated;
  return c;
}

// Builds an and/or node from simplified children: drops neutral constants, short-circuits on
// absorbing ones, flattens nested nodes of the same kind.
GroundCondition Junction(Kind kind, std::vector<GroundCondition> children) {
  const Kind neutral = kind == Kind::kAnd ? Kind::kTrue : Kind::kFalse;
  const Kind absorbing = kind == Kind::kAnd ? Kind::kFalse : Kind::kTrue;
  GroundCondition out;
  out.kind = kind;
  for (GroundCondition& c : children) {
    if (c.kind == neutral) continue;
    if (c.kind == absorbing) return Const(kind == Kind::kOr);
    if (c.kind == kind) {
      for (GroundCondition& g : c.children) out.children.push_back(std::move(g));
    } else {
      out.children.push_back(std::move(c));
    }
  }
  if (out.children.empty()) return Const(kind == Kind::kAnd);
  if (out.children.size() == 1) return std::move(out.children[0]);
  return out;
}

}  // namespace

// Does the grounding; a friend of GroundedTask so it can fill the flat arrays.
class Grounder {
 public:
  Grounder(const Domain& d, const Problem& p, const GroundOptions& o)
      : domain_(d), problem_(p), options_(o) {}

  absl::StatusOr<GroundedTask> Run();

 private:
  using Binding = std::vector<std::pair<const std::string*, uint32_t>>;

  struct TempEffect {
    GroundCondition cond;  // over temp atom ids
    std::vector<uint32_t> add, del;
    bool fired = false;
  };
  struct Candidate {
    uint32_t schema;
    std::vector<uint32_t> args;
    GroundCondition pre;
    std::vector<TempEffect> effects;  // [0] is unconditional
    bool reachable = false;
  };

  // Counts one unit of grounding work in `spent`; fails once `budget` is spent, so that a
  // combinatorial domain is an error instead of a hang. Every kStopPoll units it also asks the
  // stop token, so grounding honours the call's deadline.
  absl::Status Count(uint64_t& spent, uint64_t budget, absl::string_view units) {
    if (++spent > budget) {
      return absl::InvalidArgumentError(
          absl::StrCat("task too large to ground: more than ", budget, " ", units));
    }
    if (spent % kStopPoll == 0) return options_.stop.Check("grounding the task");
    return absl::OkStatus();
  }
  static constexpr uint64_t kStopPoll = 4096;
  // One binding completed (of action parameters or quantified variables).
  absl::Status Spend() {
    return Count(work_, options_.max_bindings,
                 "bindings of action parameters and quantified variables");
  }
  // One partial binding of action parameters tried (Enumerate), pruned or not.
  absl::Status Visit() {
    return Count(visits_, options_.max_binding_visits,
                 "partial bindings of action parameters tried (static preconditions reject most)");
  }

  uint32_t Intern(uint32_t pred, const std::vector<uint32_t>& args) {
    std::vector<uint32_t> key;
    key.reserve(args.size() + 1);
    key.push_back(pred);
    key.insert(key.end(), args.begin(), args.end());
    auto [it, inserted] = temp_index_.try_emplace(key, static_cast<uint32_t>(temp_atoms_.size()));
    if (inserted) {
      temp_atoms_.push_back(std::move(key));
      init_true_.push_back(0);
    }
    return it->second;
  }

  absl::StatusOr<uint32_t> ObjectId(const std::string& term, const Binding& b) const {
    if (!term.empty() && term[0] == '?') {
      for (auto it = b.rbegin(); it != b.rend(); ++it) {
        if (*it->first == term) return it->second;
      }
      return absl::InvalidArgumentError(absl::StrCat("unbound variable '", term, "'"));
    }
    auto it = object_index_.find(term);
    if (it == object_index_.end()) {
      return absl::InvalidArgumentError(absl::StrCat("unknown object '", term, "'"));
    }
    return it->second;
  }

  absl::StatusOr<uint32_t> AtomOf(const std::string& predicate,
                                  const std::vector<std::string>& args, const Binding& b) {
    auto p = pred_index_.find(predicate);
    if (p == pred_index_.end()) {
      return absl::InvalidArgumentError(absl::StrCat("unknown predicate '", predicate, "'"));
    }
    std::vector<uint32_t> ids;
    ids.reserve(args.size());
    for (const std::string& t : args) {
      SYM_ASSIGN_OR_RETURN(uint32_t id, ObjectId(t, b));
      ids.push_back(id);
    }
    return Intern(p->second, ids);
  }

  // For a static predicate: whether the atom is in init; nullopt for a fluent predicate.
  absl::StatusOr<std::optional<bool>> StaticHolds(const std::string& predicate,
                                                  const std::vector<std::string>& args,
                                                  const Binding& b) {
    auto p = pred_index_.find(predicate);
    if (p == pred_index_.end() || !is_static_[p->second]) return std::optional<bool>();
    std::vector<uint32_t> key{p->second};
    for (const std::string& t : args) {
      SYM_ASSIGN_OR_RETURN(uint32_t id, ObjectId(t, b));
      key.push_back(id);
    }
    auto it = temp_index_.find(key);
    return std::optional<bool>(it != temp_index_.end() && init_true_[it->second] != 0);
  }

  const std::vector<uint32_t>& ObjectsOfType(const std::string& type) {
    auto it = objects_of_type_.find(type);
    if (it != objects_of_type_.end()) return it->second;
    std::vector<uint32_t> ids;
    for (uint32_t i = 0; i < problem_.objects.size(); ++i) {
      if (domain_.IsSubtype(problem_.objects[i].type, type)) ids.push_back(i);
    }
    return objects_of_type_.emplace(type, std::move(ids)).first->second;
  }

  // Calls fn() for every binding of `vars` (appended to `b`), in object order.
  template <typename Fn>
  absl::Status ForEachBinding(const std::vector<Parameter>& vars, size_t k, Binding& b, Fn&& fn) {
    if (k == vars.size()) {
      SYM_RETURN_IF_ERROR(Spend());
      return fn();
    }
    // A copy: fn() may look up other types, and the map moves its values as it grows.
    const std::vector<uint32_t> objs = ObjectsOfType(vars[k].type);
    for (uint32_t o : objs) {
      b.emplace_back(&vars[k].name, o);
      absl::Status s = ForEachBinding(vars, k + 1, b, fn);
      b.pop_back();
      SYM_RETURN_IF_ERROR(s);
    }
    return absl::OkStatus();
  }

  // Grounds `f` into negation normal form (negated when `negate`). Static atoms and equality
  // are folded to constants when `fold_static`.
  absl::StatusOr<GroundCondition> GroundFormula(const Formula& f, Binding& b, bool negate,
                                                bool fold_static) {
    switch (f.kind) {
      case FormulaKind::kTrue:
        return Const(!negate);
      case FormulaKind::kAtom: {
        if (fold_static) {
          // A static atom is true iff init has it: look it up, never intern it (interning every
          // binding a static precondition rules out grew memory by gigabytes).
          SYM_ASSIGN_OR_RETURN(std::optional<bool> holds, StaticHolds(f.predicate, f.args, b));
          if (holds.has_value()) return Const(*holds != negate);
        }
        SYM_ASSIGN_OR_RETURN(uint32_t atom, AtomOf(f.predicate, f.args, b));
        if (collect_atoms_ != nullptr) collect_atoms_->push_back(atom);
        return Lit(atom, negate);
      }
      case FormulaKind::kEquals: {
        SYM_ASSIGN_OR_RETURN(uint32_t x, ObjectId(f.args[0], b));
        SYM_ASSIGN_OR_RETURN(uint32_t y, ObjectId(f.args[1], b));
        return Const((x == y) != negate);
      }
      case FormulaKind::kNot:
        return GroundFormula(f.children[0], b, !negate, fold_static);
      case FormulaKind::kAnd:
      case FormulaKind::kOr: {
        std::vector<GroundCondition> kids;
        for (const Formula& c : f.children) {
          SYM_ASSIGN_OR_RETURN(GroundCondition g, GroundFormula(c, b, negate, fold_static));
          kids.push_back(std::move(g));
        }
        bool is_and = (f.kind == FormulaKind::kAnd) != negate;
        return Junction(is_and ? Kind::kAnd : Kind::kOr, std::move(kids));
      }
      case FormulaKind::kImply: {
        // a -> c  ==  (not a) or c; negated: a and (not c).
        SYM_ASSIGN_OR_RETURN(GroundCondition a,
                             GroundFormula(f.children[0], b, !negate, fold_static));
        SYM_ASSIGN_OR_RETURN(GroundCondition c,
                             GroundFormula(f.children[1], b, negate, fold_static));
        std::vector<GroundCondition> kids;
        kids.push_back(std::move(a));
        kids.push_back(std::move(c));
        return Junction(negate ? Kind::kAnd : Kind::kOr, std::move(kids));
      }
      case FormulaKind::kExists:
      case FormulaKind::kForall: {
        std::vector<GroundCondition> kids;
        SYM_RETURN_IF_ERROR(ForEachBinding(f.vars, 0, b, [&]() -> absl::Status {
          SYM_ASSIGN_OR_RETURN(GroundCondition g,
                               GroundFormula(f.children[0], b, negate, fold_static));
          kids.push_back(std::move(g));
          return absl::OkStatus();
        }));
        bool is_and = (f.kind == FormulaKind::kForall) != negate;
        return Junction(is_and ? Kind::kAnd : Kind::kOr, std::move(kids));
      }
    }
    return Const(true);
  }

  absl::Status GroundEffect(const Effect& e, Binding& b, size_t group,
                            std::vector<TempEffect>& out) {
    switch (e.kind) {
      case EffectKind::kAnd:
        for (const Effect& c : e.children) SYM_RETURN_IF_ERROR(GroundEffect(c, b, group, out));
        return absl::OkStatus();
      case EffectKind::kAdd:
      case EffectKind::kDelete: {
        SYM_ASSIGN_OR_RETURN(uint32_t atom, AtomOf(e.predicate, e.args, b));
        (e.kind == EffectKind::kAdd ? out[group].add : out[group].del).push_back(atom);
        return absl::OkStatus();
      }
      case EffectKind::kForall:
        return ForEachBinding(e.vars, 0, b,
                              [&]() { return GroundEffect(e.children[0], b, group, out); });
      case EffectKind::kWhen: {
        SYM_ASSIGN_OR_RETURN(GroundCondition c, GroundFormula(e.condition, b, false, true));
        GroundCondition cond;
        if (out[group].cond.kind == Kind::kTrue) {
          cond = std::move(c);
        } else {
          std::vector<GroundCondition> both;
          both.push_back(out[group].cond);
          both.push_back(std::move(c));
          cond = Junction(Kind::kAnd, std::move(both));
        }
        if (cond.kind == Kind::kFalse) return absl::OkStatus();
        out.push_back(TempEffect{std::move(cond), {}, {}, false});
        return GroundEffect(e.children[0], b, out.size() - 1, out);
      }
      case EffectKind::kIgnored:
        return absl::OkStatus();
    }
    return absl::OkStatus();
  }

  bool Relaxed(const GroundCondition& c) const {
    switch (c.kind) {
      case Kind::kTrue:
        return true;
      case Kind::kFalse:
        return false;
      case Kind::kLiteral:
        return c.negated || reached_[c.atom];
      case Kind::kAnd:
        for (const GroundCondition& g : c.children) {
          if (!Relaxed(g)) return false;
        }
        return true;
      case Kind::kOr:
        for (const GroundCondition& g : c.children) {
          if (Relaxed(g)) return true;
        }
        return false;
    }
    return false;
  }

  // Static literals of the precondition's top-level conjunction, checked as soon as the
  // parameters they mention are bound.
  void CollectPrefilters(const ActionSchema& a, const Formula& f,
                         std::vector<std::vector<const Formula*>>& at_depth) {
    if (f.kind == FormulaKind::kAnd) {
      for (const Formula& c : f.children) CollectPrefilters(a, c, at_depth);
      return;
    }
    const Formula* lit = &f;
    if (f.kind == FormulaKind::kNot) lit = &f.children[0];
    bool usable = lit->kind == FormulaKind::kEquals ||
                  (lit->kind == FormulaKind::kAtom && is_static_[pred_index_[lit->predicate]]);
    if (!usable) return;
    int depth = 0;
    for (const std::string& t : lit->args) {
      if (t.empty() || t[0] != '?') continue;
      int idx = -1;
      for (size_t i = 0; i < a.params.size(); ++i) {
        if (a.params[i].name == t) idx = static_cast<int>(i);
      }
      if (idx < 0) return;  // not a schema parameter
      depth = std::max(depth, idx + 1);
    }
    at_depth[depth].push_back(&f);
  }

  // Whether object `o` is argument `position` of some initial atom of static predicate `pred`.
  bool InStaticProjection(uint32_t pred, size_t position, uint32_t o) {
    std::vector<char>& members = projections_[{pred, position}];
    if (members.empty()) {
      members.assign(problem_.objects.size() + 1, 0);
      members.back() = 1;  // computed
      for (size_t id = 0; id < temp_atoms_.size(); ++id) {
        const std::vector<uint32_t>& atom = temp_atoms_[id];
        if (init_true_[id] && atom[0] == pred && position + 1 < atom.size() &&
            atom[position + 1] < problem_.objects.size()) {
          members[atom[position + 1]] = 1;
        }
      }
    }
    return members[o] != 0;
  }

  // The objects each parameter of `a` can take: those of its type that appear in the right
  // place of some initial atom of every static predicate the precondition's conjunction needs
  // of it. A necessary condition, so nothing applicable is lost, and a parameter that no
  // static atom admits (a blocks domain whose (stack ?x ?y) atoms are all absent) is not
  // enumerated object by object: grounding stays about linear in the objects.
  std::vector<std::vector<uint32_t>> ParameterDomains(const ActionSchema& a) {
    // Per parameter: the (static predicate, argument position) pairs it must fill.
    std::vector<std::vector<std::pair<uint32_t, size_t>>> of_param(a.params.size());
    std::vector<const Formula*> conjunction{&a.precondition};
    while (!conjunction.empty()) {
      const Formula* f = conjunction.back();
      conjunction.pop_back();
      if (f->kind == FormulaKind::kAnd) {
        for (const Formula& c : f->children) conjunction.push_back(&c);
        continue;
      }
      if (f->kind != FormulaKind::kAtom) continue;
      auto pred = pred_index_.find(f->predicate);
      if (pred == pred_index_.end() || !is_static_[pred->second]) continue;
      for (size_t j = 0; j < f->args.size(); ++j) {
        for (size_t k = 0; k < a.params.size(); ++k) {
          if (a.params[k].name == f->args[j]) of_param[k].emplace_back(pred->second, j);
        }
      }
    }
    std::vector<std::vector<uint32_t>> domains;
    for (size_t k = 0; k < a.params.size(); ++k) {
      std::vector<uint32_t>& objs = domains.emplace_back();
      for (uint32_t o : ObjectsOfType(a.params[k].type)) {
        bool admitted = true;
        for (const auto& [pred, position] : of_param[k]) {
          admitted = admitted && InStaticProjection(pred, position, o);
        }
        if (admitted) objs.push_back(o);
      }
    }
    return domains;
  }

  // Every partial binding tried counts (Visit), pruned ones included: a domain whose static
  // preconditions reject almost everything is bounded by its work, not only by time.
  absl::Status Enumerate(uint32_t schema, const std::vector<std::vector<uint32_t>>& domains,
                         const std::vector<std::vector<const Formula*>>& filters, size_t k,
                         Binding& b, std::vector<uint32_t>& args) {
    const ActionSchema& a = domain_.actions[schema];
    SYM_RETURN_IF_ERROR(Visit());
    for (const Formula* f : filters[k]) {
      SYM_ASSIGN_OR_RETURN(GroundCondition g, GroundFormula(*f, b, false, true));
      if (g.kind == Kind::kFalse) return absl::OkStatus();
    }
    if (k == a.params.size()) {
      SYM_RETURN_IF_ERROR(Spend());
      Candidate c;
      c.schema = schema;
      c.args = args;
      SYM_ASSIGN_OR_RETURN(c.pre, GroundFormula(a.precondition, b, false, true));
      if (c.pre.kind == Kind::kFalse) return absl::OkStatus();
      c.effects.push_back(TempEffect{Const(true), {}, {}, false});
      SYM_RETURN_IF_ERROR(GroundEffect(a.effect, b, 0, c.effects));
      candidates_.push_back(std::move(c));
      return absl::OkStatus();
    }
    for (uint32_t o : domains[k]) {
      b.emplace_back(&a.params[k].name, o);
      args.push_back(o);
      absl::Status s = Enumerate(schema, domains, filters, k + 1, b, args);
      args.pop_back();
      b.pop_back();
      SYM_RETURN_IF_ERROR(s);
    }
    return absl::OkStatus();
  }

  // Maps a temp-id condition onto final ids; atoms outside the atom space never hold.
  GroundCondition Finalize(const GroundCondition& c) const {
    switch (c.kind) {
      case Kind::kTrue:
      case Kind::kFalse:
        return c;
      case Kind::kLiteral: {
        int64_t id = final_id_[c.atom];
        if (id < 0) return Const(c.negated);
        return Lit(static_cast<AtomId>(id), c.negated);
      }
      case Kind::kAnd:
      case Kind::kOr: {
        std::vector<GroundCondition> kids;
        for (const GroundCondition& g : c.children) kids.push_back(Finalize(g));
        return Junction(c.kind, std::move(kids));
      }
    }
    return c;
  }

  // Splits a finalized condition into sorted literals plus a residual; false when the
  // literals contradict each other (or the condition is false).
  bool Split(const GroundCondition& c, std::vector<GroundedTask::Literal>& lits,
             std::optional<GroundCondition>& residual) const {
    if (c.kind == Kind::kFalse) return false;
    std::vector<GroundCondition> rest;
    auto take = [&](const GroundCondition& g) {
      if (g.kind == Kind::kLiteral) {
        lits.push_back(g.atom << 1 | (g.negated ? 1u : 0u));
      } else if (g.kind != Kind::kTrue) {
        rest.push_back(g);
      }
    };
    if (c.kind == Kind::kAnd) {
      for (const GroundCondition& g : c.children) take(g);
    } else {
      take(c);
    }
    std::sort(lits.begin(), lits.end());
    lits.erase(std::unique(lits.begin(), lits.end()), lits.end());
    for (size_t i = 1; i < lits.size(); ++i) {
      if ((lits[i] >> 1) == (lits[i - 1] >> 1)) return false;  // a and not a
    }
    if (!rest.empty()) residual = Junction(Kind::kAnd, std::move(rest));
    return true;
  }

  void FinalAtomsInto(const std::vector<uint32_t>& temp, std::vector<AtomId>& out) const {
    out.clear();
    for (uint32_t t : temp) {
      if (final_id_[t] >= 0) out.push_back(static_cast<AtomId>(final_id_[t]));
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

  // Split(Finalize(c)) without building trees for the usual literal conjunctions.
  bool SplitTemp(const GroundCondition& c, std::vector<GroundedTask::Literal>& lits,
                 std::optional<GroundCondition>& residual) const {
    auto simple = [](const GroundCondition& g) { return g.kind == Kind::kLiteral; };
    bool flat = c.kind == Kind::kTrue || c.kind == Kind::kLiteral ||
                (c.kind == Kind::kAnd && std::all_of(c.children.begin(), c.children.end(), simple));
    if (!flat) return Split(Finalize(c), lits, residual);
    auto take = [&](const GroundCondition& g) {
      int64_t id = final_id_[g.atom];
      if (id < 0) return g.negated;  // the atom never holds
      lits.push_back(static_cast<uint32_t>(id) << 1 | (g.negated ? 1u : 0u));
      return true;
    };
    if (c.kind == Kind::kLiteral && !take(c)) return false;
    if (c.kind == Kind::kAnd) {
      for (const GroundCondition& g : c.children) {
        if (!take(g)) return false;
      }
    }
    std::sort(lits.begin(), lits.end());
    lits.erase(std::unique(lits.begin(), lits.end()), lits.end());
    for (size_t i = 1; i < lits.size(); ++i) {
      if ((lits[i] >> 1) == (lits[i - 1] >> 1)) return false;  // a and not a
    }
    return true;
  }

  const Domain& domain_;
  const Problem& problem_;
  GroundOptions options_;
  absl::flat_hash_map<std::string, uint32_t> object_index_;
  absl::flat_hash_map<std::string, uint32_t> pred_index_;
  absl::flat_hash_map<std::string, std::vector<uint32_t>> objects_of_type_;
  std::vector<char> is_static_;                    // per predicate
  std::vector<std::vector<uint32_t>> temp_atoms_;  // [predicate, args...]
  absl::flat_hash_map<std::vector<uint32_t>, uint32_t> temp_index_;
  std::vector<char> init_true_;  // per temp atom
  std::vector<char> reached_;    // per temp atom
  std::vector<int64_t> final_id_;
  std::vector<Candidate> candidates_;
  std::vector<uint32_t>* collect_atoms_ = nullptr;
  uint64_t work_ = 0;
  uint64_t visits_ = 0;
  // Per (static predicate, argument position): which objects appear there in the initial
  // state (one flag per object, and a last one that says it is computed).
  absl::flat_hash_map<std::pair<uint32_t, size_t>, std::vector<char>> projections_;
};

namespace {

// RESOURCE_EXHAUSTED when `count` exceeds a nonzero `limit`.
absl::Status WithinLimit(size_t count, size_t limit, absl::string_view what) {
  if (limit == 0 || count <= limit) return absl::OkStatus();
  return absl::ResourceExhaustedError(
      absl::StrCat("the task has ", count, " ", what, ", more than the limit of ", limit));
}

}  // namespace

absl::StatusOr<GroundedTask> Grounder::Run() {
  SYM_RETURN_IF_ERROR(WithinLimit(problem_.objects.size(), options_.limits.max_objects, "objects"));
  SYM_RETURN_IF_ERROR(options_.stop.Check("grounding the task"));
  GroundedTask t;
  t.objects_ = problem_.objects;
  for (uint32_t i = 0; i < problem_.objects.size(); ++i) {
    object_index_.emplace(problem_.objects[i].name, i);
  }
  for (uint32_t i = 0; i < domain_.predicates.size(); ++i) {
    pred_index_.emplace(domain_.predicates[i].name, i);
  }
  // Static predicates: those no action changes.
  is_static_.assign(domain_.predicates.size(), 1);
  std::vector<const Effect*> stack;
  for (const ActionSchema& a : domain_.actions) stack.push_back(&a.effect);
  while (!stack.empty()) {
    const Effect* e = stack.back();
    stack.pop_back();
    if (e->kind == EffectKind::kAdd || e->kind == EffectKind::kDelete) {
      auto it = pred_index_.find(e->predicate);
      if (it != pred_index_.end()) is_static_[it->second] = 0;
    }
    for (const Effect& c : e->children) stack.push_back(&c);
  }

  Binding empty;
  std::vector<uint32_t> init_atoms;
  const Vocabulary vocabulary = domain_.vocabulary();
  const ObjectTable objects(problem_.objects, vocabulary.constants);
  for (const Atom& a : problem_.init) {
    if (absl::Status s = vocabulary.CheckAtom(a, objects); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("init: ", s.message()));
    }
    SYM_ASSIGN_OR_RETURN(uint32_t id, AtomOf(a.predicate, a.args, empty));
    init_true_[id] = 1;
    init_atoms.push_back(id);
  }

  // Goal atoms (unfolded, so each goal literal keeps an atom).
  std::vector<uint32_t> goal_atoms;
  collect_atoms_ = &goal_atoms;
  SYM_ASSIGN_OR_RETURN(GroundCondition goal, GroundFormula(problem_.goal, empty, false, false));
  collect_atoms_ = nullptr;

  for (uint32_t s = 0; s < domain_.actions.size(); ++s) {
    const ActionSchema& a = domain_.actions[s];
    std::vector<std::vector<const Formula*>> filters(a.params.size() + 1);
    CollectPrefilters(a, a.precondition, filters);
    Binding b;
    std::vector<uint32_t> args;
    SYM_RETURN_IF_ERROR(Enumerate(s, ParameterDomains(a), filters, 0, b, args));
  }

  // Relaxed reachability: negative literals are assumed satisfiable, so this over-approximates
  // the reachable atoms and actions.
  reached_.assign(temp_atoms_.size(), 0);
  for (uint32_t id : init_atoms) reached_[id] = 1;
  for (bool changed = true; changed;) {
    changed = false;
    SYM_RETURN_IF_ERROR(options_.stop.Check("computing the reachable atoms"));
    for (Candidate& c : candidates_) {
      if (!c.reachable) {
        if (!Relaxed(c.pre)) continue;
        c.reachable = true;
        changed = true;
      }
      for (TempEffect& e : c.effects) {
        if (e.fired || !Relaxed(e.cond)) continue;
        e.fired = true;
        for (uint32_t atom : e.add) {
          if (!reached_[atom]) {
            reached_[atom] = 1;
            changed = true;
          }
        }
      }
    }
  }

  // The atom space, in (predicate, arguments) order.
  if (options_.all_type_consistent_atoms) {
    for (uint32_t p = 0; p < domain_.predicates.size(); ++p) {
      if (is_static_[p]) continue;
      Binding b;
      const PredicateDef& def = domain_.predicates[p];
      SYM_RETURN_IF_ERROR(ForEachBinding(def.params, 0, b, [&]() -> absl::Status {
        std::vector<uint32_t> ids;
        for (const auto& [name, obj] : b) ids.push_back(obj);
        uint32_t id = Intern(p, ids);
        if (id >= reached_.size()) reached_.resize(id + 1, 0);
        reached_[id] = 1;
        return absl::OkStatus();
      }));
    }
  }
  reached_.resize(temp_atoms_.size(), 0);
  std::vector<uint32_t> space;
  for (uint32_t id = 0; id < temp_atoms_.size(); ++id) {
    if (reached_[id] || init_true_[id]) space.push_back(id);
  }
  for (uint32_t id : goal_atoms) space.push_back(id);
  std::sort(space.begin(), space.end(),
            [this](uint32_t x, uint32_t y) { return temp_atoms_[x] < temp_atoms_[y]; });
  space.erase(std::unique(space.begin(), space.end()), space.end());
  SYM_RETURN_IF_ERROR(WithinLimit(space.size(), options_.limits.max_atoms, "atoms"));
  final_id_.assign(temp_atoms_.size(), -1);
  for (size_t i = 0; i < space.size(); ++i) {
    final_id_[space[i]] = static_cast<int64_t>(i);
    const std::vector<uint32_t>& key = temp_atoms_[space[i]];
    Atom atom{domain_.predicates[key[0]].name, {}, false};
    for (size_t j = 1; j < key.size(); ++j) atom.args.push_back(problem_.objects[key[j]].name);
    t.atoms_.push_back(std::move(atom));
  }
  t.words_ = WordsForAtoms(t.atoms_.size());
  t.initial_ = State(t.atoms_.size());
  for (uint32_t id : init_atoms) t.initial_.Set(static_cast<AtomId>(final_id_[id]));

  // Goal.
  t.goal_ = Finalize(goal);
  {
    GroundCondition g = goal;  // unfolded: every literal has an id
    std::vector<GoalLiteral> lits;
    bool conjunctive = true;
    auto take = [&](const GroundCondition& c) {
      if (c.kind == Kind::kLiteral) {
        lits.push_back(GoalLiteral{static_cast<AtomId>(final_id_[c.atom]), !c.negated});
      } else if (c.kind != Kind::kTrue) {
        conjunctive = false;
      }
    };
    if (g.kind == Kind::kAnd) {
      for (const GroundCondition& c : g.children) take(c);
    } else {
      take(g);
    }
    if (auto literals = problem_.GoalLiterals(); literals.has_value()) {
      // Keep the written order and duplicates-free form of a literal goal.
      lits.clear();
      conjunctive = true;
      for (const Atom& a : *literals) {
        SYM_ASSIGN_OR_RETURN(uint32_t id, AtomOf(a.predicate, a.args, empty));
        GoalLiteral gl{static_cast<AtomId>(final_id_[id]), !a.negated};
        if (std::find(lits.begin(), lits.end(), gl) == lits.end()) lits.push_back(gl);
      }
    }
    if (conjunctive) t.goal_literals_ = std::move(lits);
  }

  // Actions.
  std::vector<GroundedTask::Literal> lits;
  std::vector<uint32_t> add, del;
  std::vector<AtomId> fadd, fdel;
  for (const Candidate& c : candidates_) {
    if (!c.reachable) continue;
    GroundedTask::Op op;
    lits.clear();
    std::optional<GroundCondition> residual;
    if (!SplitTemp(c.pre, lits, residual)) continue;
    op.pre_begin = static_cast<uint32_t>(t.lits_.size());
    t.lits_.insert(t.lits_.end(), lits.begin(), lits.end());
    op.pre_end = static_cast<uint32_t>(t.lits_.size());
    if (residual.has_value()) {
      op.residual = static_cast<int32_t>(t.residuals_.size());
      t.residuals_.push_back(std::move(*residual));
    }
    add.assign(c.effects[0].add.begin(), c.effects[0].add.end());
    del.assign(c.effects[0].del.begin(), c.effects[0].del.end());
    // Conditional effects go straight into the flat arrays; the op's range stays contiguous.
    op.ce_begin = static_cast<uint32_t>(t.cond_effects_.size());
    for (size_t i = 1; i < c.effects.size(); ++i) {
      const TempEffect& e = c.effects[i];
      if (!e.fired) continue;  // its condition never holds in a reachable state
      lits.clear();
      std::optional<GroundCondition> cond_residual;
      if (!SplitTemp(e.cond, lits, cond_residual)) continue;
      if (lits.empty() && !cond_residual.has_value()) {  // always true: unconditional
        add.insert(add.end(), e.add.begin(), e.add.end());
        del.insert(del.end(), e.del.begin(), e.del.end());
        continue;
      }
      FinalAtomsInto(e.add, fadd);
      FinalAtomsInto(e.del, fdel);
      if (fadd.empty() && fdel.empty()) continue;
      GroundedTask::CondEffect ce;
      ce.cond_begin = static_cast<uint32_t>(t.lits_.size());
      t.lits_.insert(t.lits_.end(), lits.begin(), lits.end());
      ce.cond_end = static_cast<uint32_t>(t.lits_.size());
      if (cond_residual.has_value()) {
        ce.residual = static_cast<int32_t>(t.residuals_.size());
        t.residuals_.push_back(std::move(*cond_residual));
      }
      ce.add_begin = static_cast<uint32_t>(t.effect_atoms_.size());
      t.effect_atoms_.insert(t.effect_atoms_.end(), fadd.begin(), fadd.end());
      ce.add_end = ce.del_begin = static_cast<uint32_t>(t.effect_atoms_.size());
      t.effect_atoms_.insert(t.effect_atoms_.end(), fdel.begin(), fdel.end());
      ce.del_end = static_cast<uint32_t>(t.effect_atoms_.size());
      t.cond_effects_.push_back(ce);
    }
    FinalAtomsInto(add, fadd);
    FinalAtomsInto(del, fdel);
    op.add_begin = static_cast<uint32_t>(t.effect_atoms_.size());
    t.effect_atoms_.insert(t.effect_atoms_.end(), fadd.begin(), fadd.end());
    op.add_end = op.del_begin = static_cast<uint32_t>(t.effect_atoms_.size());
    t.effect_atoms_.insert(t.effect_atoms_.end(), fdel.begin(), fdel.end());
    op.del_end = static_cast<uint32_t>(t.effect_atoms_.size());
    op.ce_end = static_cast<uint32_t>(t.cond_effects_.size());
    t.ops_.push_back(op);
    GroundAction ga{domain_.actions[c.schema].name, {}};
    for (uint32_t o : c.args) ga.args.push_back(problem_.objects[o].name);
    t.actions_.push_back(std::move(ga));
  }

  SYM_RETURN_IF_ERROR(WithinLimit(t.actions_.size(), options_.limits.max_actions, "actions"));
  for (AtomId i = 0; i < t.atoms_.size(); ++i) t.atom_index_.emplace(t.atoms_[i], i);
  for (ActionId i = 0; i < t.actions_.size(); ++i) t.action_index_.emplace(t.actions_[i], i);
  t.BuildTriggers();
  return t;
}

void GroundedTask::BuildTriggers() {
  std::vector<uint32_t> uses(atoms_.size(), 0);
  for (const Op& op : ops_) {
    for (uint32_t i = op.pre_begin; i < op.pre_end; ++i) {
      if ((lits_[i] & 1u) == 0) ++uses[lits_[i] >> 1];
    }
  }
  std::vector<int64_t> trigger(ops_.size(), -1);
  std::vector<uint32_t> count(atoms_.size() + 1, 0);
  for (ActionId a = 0; a < ops_.size(); ++a) {
    const Op& op = ops_[a];
    for (uint32_t i = op.pre_begin; i < op.pre_end; ++i) {
      if ((lits_[i] & 1u) != 0) continue;
      AtomId atom = lits_[i] >> 1;
      if (trigger[a] < 0 || uses[atom] < uses[trigger[a]]) trigger[a] = atom;
    }
    if (trigger[a] < 0) {
      untriggered_ops_.push_back(a);
    } else {
      ++count[trigger[a] + 1];
    }
  }
  for (size_t i = 1; i < count.size(); ++i) count[i] += count[i - 1];
  trigger_begin_ = count;
  trigger_ops_.assign(ops_.size() - untriggered_ops_.size(), 0);
  std::vector<uint32_t> fill(count.begin(), count.end() - 1);
  for (ActionId a = 0; a < ops_.size(); ++a) {
    if (trigger[a] >= 0) trigger_ops_[fill[trigger[a]]++] = a;
  }
  trigger_words_.clear();
  trigger_masks_.clear();
  for (size_t w = 0; w < words_; ++w) {
    uint64_t mask = 0;
    for (size_t b = 0; b < 64 && w * 64 + b < atoms_.size(); ++b) {
      const size_t atom = w * 64 + b;
      if (trigger_begin_[atom + 1] > trigger_begin_[atom]) mask |= uint64_t{1} << b;
    }
    if (mask == 0) continue;
    trigger_words_.push_back(static_cast<uint32_t>(w));
    trigger_masks_.push_back(mask);
  }
}

std::optional<AtomId> GroundedTask::FindAtom(const Atom& positive_atom) const {
  auto it = atom_index_.find(positive_atom);
  if (it == atom_index_.end()) return std::nullopt;
  return it->second;
}

std::optional<ActionId> GroundedTask::FindAction(const GroundAction& action) const {
  auto it = action_index_.find(action);
  if (it == action_index_.end()) return std::nullopt;
  return it->second;
}

bool GroundedTask::Applicable(absl::Span<const uint64_t> bits, ActionId a) const {
  const Op& op = ops_[a];
  return LiteralsHold(bits, op.pre_begin, op.pre_end) &&
         (op.residual < 0 || residuals_[op.residual].Holds(bits));
}

void GroundedTask::Apply(absl::Span<const uint64_t> parent, ActionId a, uint64_t* out) const {
  const Op& op = ops_[a];
  std::memcpy(out, parent.data(), words_ * sizeof(uint64_t));
  // Conditions read the pre-state (`parent`, which `out` does not alias), each once; all
  // deletes go before all adds.
  absl::InlinedVector<uint32_t, 32> fired;
  for (uint32_t i = op.del_begin; i < op.del_end; ++i) {
    AtomId atom = effect_atoms_[i];
    out[atom >> 6] &= ~(uint64_t{1} << (atom & 63));
  }
  for (uint32_t c = op.ce_begin; c < op.ce_end; ++c) {
    const CondEffect& ce = cond_effects_[c];
    if (!EffectFires(parent, ce)) continue;
    fired.push_back(c);
    for (uint32_t i = ce.del_begin; i < ce.del_end; ++i) {
      AtomId atom = effect_atoms_[i];
      out[atom >> 6] &= ~(uint64_t{1} << (atom & 63));
    }
  }
  for (uint32_t i = op.add_begin; i < op.add_end; ++i) {
    AtomId atom = effect_atoms_[i];
    out[atom >> 6] |= uint64_t{1} << (atom & 63);
  }
  for (uint32_t c : fired) {
    const CondEffect& ce = cond_effects_[c];
    for (uint32_t i = ce.add_begin; i < ce.add_end; ++i) {
      AtomId atom = effect_atoms_[i];
      out[atom >> 6] |= uint64_t{1} << (atom & 63);
    }
  }
}

void GroundedTask::ApplicableActions(absl::Span<const uint64_t> bits,
                                     std::vector<ActionId>& out) const {
  const size_t first = out.size();
  for (size_t i = 0; i < trigger_words_.size(); ++i) {
    const size_t w = trigger_words_[i];
    for (uint64_t word = bits[w] & trigger_masks_[i]; word != 0; word &= word - 1) {
      AtomId atom = static_cast<AtomId>(w * 64 + __builtin_ctzll(word));
      for (uint32_t i = trigger_begin_[atom], end = trigger_begin_[atom + 1]; i < end; ++i) {
        ActionId a = trigger_ops_[i];
        if (Applicable(bits, a)) out.push_back(a);
      }
    }
  }
  for (ActionId a : untriggered_ops_) {
    if (Applicable(bits, a)) out.push_back(a);
  }
  std::sort(out.begin() + first, out.end());
}

std::vector<Atom> GroundedTask::PreconditionLiterals(ActionId a) const {
  std::vector<Atom> out;
  const Op& op = ops_[a];
  for (uint32_t i = op.pre_begin; i < op.pre_end; ++i) {
    Atom atom = atoms_[lits_[i] >> 1];
    atom.negated = (lits_[i] & 1u) != 0;
    out.push_back(std::move(atom));
  }
  return out;
}

std::string GroundedTask::DescribeUnmet(absl::Span<const uint64_t> bits, ActionId a) const {
  const Op& op = ops_[a];
  std::vector<std::string> unmet;
  for (uint32_t i = op.pre_begin; i < op.pre_end; ++i) {
    AtomId atom = lits_[i] >> 1;
    bool negated = (lits_[i] & 1u) != 0;
    if (TestBit(bits, atom) == negated) {
      Atom x = atoms_[atom];
      x.negated = negated;
      unmet.push_back(x.ToString());
    }
  }
  if (op.residual >= 0 && !residuals_[op.residual].Holds(bits)) {
    unmet.push_back("(a quantified or disjunctive condition)");
  }
  return absl::StrJoin(unmet, ", ");
}

std::vector<AtomId> GroundedTask::StaticAtoms() const {
  std::vector<char> changed(atoms_.size(), 0);
  for (AtomId a : effect_atoms_) changed[a] = 1;  // every action's and conditional effect's
  std::vector<AtomId> out;
  for (AtomId a = 0; a < atoms_.size(); ++a) {
    if (!changed[a]) out.push_back(a);
  }
  return out;
}

absl::StatusOr<GroundedTask> Ground(const Domain& domain, const Problem& problem,
                                    const GroundOptions& options) {
  Grounder g(domain, problem, options);
  return g.Run();
}

absl::StatusOr<TaskInfo> MakeTaskInfo(const Domain& domain, const Problem& problem,
                                      const GroundedTask& task) {
  if (!task.goal_literals().has_value()) {
    return absl::FailedPreconditionError(
        absl::StrCat("problem '", problem.name,
                     "': the goal is not a conjunction of literals, which a task cannot express"));
  }
  TaskInfo info;
  info.problem_name = problem.name;
  info.vocabulary = domain.vocabulary();
  info.objects = task.objects();
  info.atoms = task.atoms();
  info.actions = task.actions();
  info.goal = *task.goal_literals();
  info.initial = task.initial();
  info.static_atoms = task.StaticAtoms();
  info.mutex_groups = task.MutexGroups();
  info.BuildIndex();
  return info;
}

}  // namespace symbolizer::pddl
