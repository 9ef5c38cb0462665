#include "core/pddl/validate.h"

#include <algorithm>
#include <string>
#include <utility>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/util/status_macros.h"

namespace symbolizer::pddl {
namespace {

using StateSet = absl::flat_hash_set<Atom>;
using Binding = std::vector<std::pair<std::string, std::string>>;  // variable -> object

class Interpreter {
 public:
  Interpreter(const Domain& d, const Problem& p) : domain_(d), problem_(p) {}

  std::string Resolve(const std::string& term, const Binding& b) const {
    for (auto it = b.rbegin(); it != b.rend(); ++it) {
      if (it->first == term) return it->second;
    }
    return term;
  }

  Atom Substitute(const std::string& predicate, const std::vector<std::string>& args,
                  const Binding& b) const {
    Atom a{predicate, {}, false};
    for (const std::string& t : args) a.args.push_back(Resolve(t, b));
    return a;
  }

  template <typename Fn>
  void ForEachBinding(const std::vector<Parameter>& vars, size_t k, Binding& b, Fn&& fn) const {
    if (k == vars.size()) {
      fn();
      return;
    }
    for (const Object& o : problem_.objects) {
      if (!domain_.IsSubtype(o.type, vars[k].type)) continue;
      b.emplace_back(vars[k].name, o.name);
      ForEachBinding(vars, k + 1, b, fn);
      b.pop_back();
    }
  }

  bool Holds(const Formula& f, Binding& b, const StateSet& s) const {
    switch (f.kind) {
      case FormulaKind::kTrue:
        return true;
      case FormulaKind::kAtom:
        return s.contains(Substitute(f.predicate, f.args, b));
      case FormulaKind::kEquals:
        return Resolve(f.args[0], b) == Resolve(f.args[1], b);
      case FormulaKind::kNot:
        return !Holds(f.children[0], b, s);
      case FormulaKind::kAnd:
        for (const Formula& c : f.children) {
          if (!Holds(c, b, s)) return false;
        }
        return true;
      case FormulaKind::kOr:
        for (const Formula& c : f.children) {
          if (Holds(c, b, s)) return true;
        }
        return false;
      case FormulaKind::kImply:
        return !Holds(f.children[0], b, s) || Holds(f.children[1], b, s);
      case FormulaKind::kForall:
      case FormulaKind::kExists: {
        const bool forall = f.kind == FormulaKind::kForall;
        bool result = forall;
        ForEachBinding(f.vars, 0, b, [&] {
          if (result == forall && Holds(f.children[0], b, s) != forall) result = !forall;
        });
        return result;
      }
    }
    return false;
  }

  void Collect(const Effect& e, Binding& b, const StateSet& s, std::vector<Atom>& add,
               std::vector<Atom>& del) const {
    switch (e.kind) {
      case EffectKind::kAnd:
        for (const Effect& c : e.children) Collect(c, b, s, add, del);
        return;
      case EffectKind::kAdd:
        add.push_back(Substitute(e.predicate, e.args, b));
        return;
      case EffectKind::kDelete:
        del.push_back(Substitute(e.predicate, e.args, b));
        return;
      case EffectKind::kForall:
        ForEachBinding(e.vars, 0, b, [&] { Collect(e.children[0], b, s, add, del); });
        return;
      case EffectKind::kWhen:
        if (Holds(e.condition, b, s)) Collect(e.children[0], b, s, add, del);
        return;
      case EffectKind::kIgnored:
        return;
    }
  }

  std::string Render(const Formula& f, const Binding& b) const {
    Formula g = f;
    Rebind(g, b);
    return FormulaToString(g);
  }

  void Rebind(Formula& f, const Binding& b) const {
    for (std::string& t : f.args) t = Resolve(t, b);
    for (Formula& c : f.children) {
      if (f.kind == FormulaKind::kForall || f.kind == FormulaKind::kExists) {
        Binding inner = b;
        for (const Parameter& v : f.vars) inner.emplace_back(v.name, v.name);  // shadow
        Rebind(c, inner);
      } else {
        Rebind(c, b);
      }
    }
  }

  // The false conjuncts of a precondition, rendered ground.
  void Unmet(const Formula& f, Binding& b, const StateSet& s, std::vector<std::string>& out) const {
    if (f.kind == FormulaKind::kAnd) {
      for (const Formula& c : f.children) Unmet(c, b, s, out);
      return;
    }
    if (!Holds(f, b, s)) out.push_back(Render(f, b));
  }

  // Checks the step and binds its parameters.
  absl::StatusOr<const ActionSchema*> Bind(const GroundAction& a, Binding& b) const {
    const ActionSchema* schema = domain_.FindAction(a.name);
    if (schema == nullptr)
      return absl::InvalidArgumentError(absl::StrCat("unknown action '", a.name, "'"));
    if (schema->params.size() != a.args.size()) {
      return absl::InvalidArgumentError(absl::StrCat("action '", a.name, "' takes ",
                                                     schema->params.size(), " arguments, got ",
                                                     a.args.size()));
    }
    for (size_t i = 0; i < a.args.size(); ++i) {
      const Object* o = problem_.FindObject(a.args[i]);
      if (o == nullptr) {
        return absl::InvalidArgumentError(absl::StrCat("unknown object '", a.args[i], "'"));
      }
      if (!domain_.IsSubtype(o->type, schema->params[i].type)) {
        return absl::InvalidArgumentError(absl::StrCat(
            "argument ", i + 1, " '", o->name, "' has type '", o->type, "', parameter ",
            schema->params[i].name, " needs '", schema->params[i].type, "'"));
      }
      b.emplace_back(schema->params[i].name, a.args[i]);
    }
    return schema;
  }

  // Applies `a` to `s` in place; FAILED_PRECONDITION naming the unmet literals.
  absl::Status Apply(const GroundAction& a, StateSet& s) const {
    Binding b;
    SYM_ASSIGN_OR_RETURN(const ActionSchema* schema, Bind(a, b));
    if (!Holds(schema->precondition, b, s)) {
      std::vector<std::string> unmet;
      Unmet(schema->precondition, b, s, unmet);
      return absl::FailedPreconditionError(
          absl::StrCat("unmet precondition ", absl::StrJoin(unmet, ", ")));
    }
    std::vector<Atom> add, del;
    Collect(schema->effect, b, s, add, del);
    for (const Atom& x : del) s.erase(x);
    for (Atom& x : add) s.insert(std::move(x));
    return absl::OkStatus();
  }

 private:
  const Domain& domain_;
  const Problem& problem_;
};

}  // namespace

absl::Status ValidatePlan(const Domain& domain, const Problem& problem,
                          absl::Span<const GroundAction> plan) {
  Interpreter interp(domain, problem);
  StateSet state(problem.init.begin(), problem.init.end());
  for (size_t i = 0; i < plan.size(); ++i) {
    absl::Status s = interp.Apply(plan[i], state);
    if (!s.ok()) {
      return absl::Status(s.code(), absl::StrCat("step ", i + 1, " of ", plan.size(), " ",
                                                 plan[i].ToString(), ": ", s.message()));
    }
  }
  Binding b;
  if (!interp.Holds(problem.goal, b, state)) {
    std::vector<std::string> unmet;
    interp.Unmet(problem.goal, b, state, unmet);
    return absl::FailedPreconditionError(absl::StrCat("after ", plan.size(),
                                                      " steps the goal does not hold: unmet ",
                                                      absl::StrJoin(unmet, ", ")));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<Atom>> ApplyLifted(const Domain& domain, const Problem& problem,
                                              const std::vector<Atom>& state,
                                              const GroundAction& action) {
  Interpreter interp(domain, problem);
  StateSet s(state.begin(), state.end());
  SYM_RETURN_IF_ERROR(interp.Apply(action, s));
  std::vector<Atom> out(s.begin(), s.end());
  std::sort(out.begin(), out.end());
  return out;
}

bool ApplicableLifted(const Domain& domain, const Problem& problem, const std::vector<Atom>& state,
                      const GroundAction& action) {
  Interpreter interp(domain, problem);
  StateSet s(state.begin(), state.end());
  return interp.Apply(action, s).ok();
}

}  // namespace symbolizer::pddl
