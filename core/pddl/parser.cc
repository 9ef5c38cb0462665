// Domain and problem parsers over the S-expression tree. Every error names the position of the
// offending word or list.
#include <algorithm>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/pddl/pddl.h"
#include "core/task/type_hierarchy.h"
#include "core/util/status_macros.h"

namespace symbolizer::pddl {

Vocabulary Domain::vocabulary() const {
  Vocabulary v;
  v.domain_name = name;
  v.types = types;
  v.predicates = predicates;
  for (const ActionSchema& a : actions) v.actions.push_back(ActionDef{a.name, a.params});
  v.constants = constants;
  return v;
}

const ActionSchema* Domain::FindAction(absl::string_view n) const {
  for (const ActionSchema& a : actions) {
    if (a.name == n) return &a;
  }
  return nullptr;
}

const PredicateDef* Domain::FindPredicate(absl::string_view n) const {
  for (const PredicateDef& p : predicates) {
    if (p.name == n) return &p;
  }
  return nullptr;
}

bool Domain::IsSubtype(absl::string_view type, absl::string_view ancestor) const {
  return IsSubtypeIn(types, type, ancestor);
}

std::optional<std::vector<Atom>> Problem::GoalLiterals() const {
  std::vector<Atom> out;
  // Literals, possibly under nested conjunctions; anything else is not a literal goal.
  std::vector<const Formula*> stack{&goal};
  while (!stack.empty()) {
    const Formula* f = stack.back();
    stack.pop_back();
    switch (f->kind) {
      case FormulaKind::kTrue:
        break;
      case FormulaKind::kAnd:
        for (auto it = f->children.rbegin(); it != f->children.rend(); ++it) stack.push_back(&*it);
        break;
      case FormulaKind::kAtom:
        out.push_back(Atom{f->predicate, f->args, false});
        break;
      case FormulaKind::kNot:
        if (f->children.size() == 1 && f->children[0].kind == FormulaKind::kAtom) {
          out.push_back(Atom{f->children[0].predicate, f->children[0].args, true});
          break;
        }
        return std::nullopt;
      default:
        return std::nullopt;
    }
  }
  return out;
}

const Object* Problem::FindObject(absl::string_view n) const {
  for (const Object& o : objects) {
    if (o.name == n) return &o;
  }
  return nullptr;
}

std::string FormulaToString(const Formula& f) {
  auto vars = [](const std::vector<Parameter>& ps) {
    std::vector<std::string> parts;
    for (const Parameter& p : ps) parts.push_back(absl::StrCat(p.name, " - ", p.type));
    return absl::StrCat("(", absl::StrJoin(parts, " "), ")");
  };
  auto kids = [&f]() {
    std::vector<std::string> parts;
    for (const Formula& c : f.children) parts.push_back(FormulaToString(c));
    return absl::StrJoin(parts, " ");
  };
  switch (f.kind) {
    case FormulaKind::kTrue:
      return "(and)";
    case FormulaKind::kAtom:
      return f.args.empty() ? absl::StrCat("(", f.predicate, ")")
                            : absl::StrCat("(", f.predicate, " ", absl::StrJoin(f.args, " "), ")");
    case FormulaKind::kEquals:
      return absl::StrCat("(= ", absl::StrJoin(f.args, " "), ")");
    case FormulaKind::kNot:
      return absl::StrCat("(not ", kids(), ")");
    case FormulaKind::kAnd:
      return absl::StrCat("(and ", kids(), ")");
    case FormulaKind::kOr:
      return absl::StrCat("(or ", kids(), ")");
    case FormulaKind::kImply:
      return absl::StrCat("(imply ", kids(), ")");
    case FormulaKind::kExists:
      return absl::StrCat("(exists ", vars(f.vars), " ", kids(), ")");
    case FormulaKind::kForall:
      return absl::StrCat("(forall ", vars(f.vars), " ", kids(), ")");
  }
  return "";
}

namespace {

bool IsSupportedRequirement(absl::string_view r) {
  static constexpr absl::string_view kSupported[] = {":strips",
                                                     ":typing",
                                                     ":negative-preconditions",
                                                     ":disjunctive-preconditions",
                                                     ":equality",
                                                     ":existential-preconditions",
                                                     ":universal-preconditions",
                                                     ":quantified-preconditions",
                                                     ":conditional-effects",
                                                     ":adl",
                                                     ":action-costs"};
  return std::find(std::begin(kSupported), std::end(kSupported), r) != std::end(kSupported);
}

// Shared state of one parse: the source name and the symbol tables built so far.
class Parser {
 public:
  explicit Parser(absl::string_view source, const StopToken* stop = nullptr)
      : source_(source), stop_(stop) {}

  absl::Status Error(Position pos, absl::string_view message) const {
    return ErrorAt(source_, pos, message);
  }

  absl::StatusOr<Domain> ParseDomain(const SExpr& top) {
    Domain d;
    if (!top.HeadIs("define")) return Error(top.pos, "expected '(define (domain <name>) ...)'");
    if (top.items.size() < 2 || !top.items[1].HeadIs("domain") || top.items[1].items.size() != 2 ||
        top.items[1].items[1].is_list) {
      Position p = top.items.size() >= 2 ? top.items[1].pos : top.pos;
      return Error(p, "expected '(domain <name>)'");
    }
    d.name = top.items[1].items[1].word;
    domain_ = &d;
    bool seen_predicates = false;
    for (size_t i = 2; i < top.items.size(); ++i) {
      const SExpr& sec = top.items[i];
      if (!sec.is_list || sec.items.empty() || sec.items[0].is_list) {
        return Error(sec.pos, "expected a domain section such as '(:predicates ...)'");
      }
      const std::string& head = sec.items[0].word;
      if (head == ":requirements") {
        for (size_t j = 1; j < sec.items.size(); ++j) {
          const SExpr& r = sec.items[j];
          if (r.is_list) return Error(r.pos, "expected a requirement flag");
          if (!IsSupportedRequirement(r.word)) {
            return Error(r.pos, absl::StrCat("unsupported requirement '", r.word, "'"));
          }
          d.requirements.push_back(r.word);
        }
      } else if (head == ":types") {
        SYM_RETURN_IF_ERROR(ParseTypes(sec, d));
      } else if (head == ":constants") {
        SYM_ASSIGN_OR_RETURN(std::vector<TypedName> names, ParseTypedList(sec, 1, false));
        for (const TypedName& n : names) {
          if (!constants_.emplace(n.name, d.constants.size()).second) {
            return Error(n.pos, absl::StrCat("duplicate constant '", n.name, "'"));
          }
          d.constants.push_back(Object{n.name, n.type});
        }
      } else if (head == ":predicates") {
        if (seen_predicates) return Error(sec.pos, "duplicate ':predicates' section");
        seen_predicates = true;
        for (size_t j = 1; j < sec.items.size(); ++j) {
          const SExpr& p = sec.items[j];
          if (!p.is_list || p.items.empty() || p.items[0].is_list) {
            return Error(p.pos, "expected a predicate declaration '(<name> ?x ...)'");
          }
          const std::string& pname = p.items[0].word;
          if (d.FindPredicate(pname) != nullptr) {
            return Error(p.items[0].pos, absl::StrCat("duplicate predicate '", pname, "'"));
          }
          SYM_ASSIGN_OR_RETURN(std::vector<TypedName> params, ParseTypedList(p, 1, true));
          PredicateDef def{pname, {}};
          SYM_RETURN_IF_ERROR(AppendParams(params, def.params));
          d.predicates.push_back(std::move(def));
        }
      } else if (head == ":functions") {
        SYM_RETURN_IF_ERROR(CheckFunctions(sec));
      } else if (head == ":action") {
        SYM_ASSIGN_OR_RETURN(ActionSchema a, ParseAction(sec));
        if (d.FindAction(a.name) != nullptr) {
          return Error(sec.items[1].pos, absl::StrCat("duplicate action '", a.name, "'"));
        }
        d.actions.push_back(std::move(a));
      } else if (head == ":durative-action" || head == ":derived" || head == ":process" ||
                 head == ":event" || head == ":constraints") {
        return Error(sec.items[0].pos, absl::StrCat("unsupported construct '", head, "'"));
      } else {
        return Error(sec.items[0].pos, absl::StrCat("unknown domain section '", head, "'"));
      }
    }
    domain_ = nullptr;
    return d;
  }

  absl::StatusOr<Problem> ParseProblem(const SExpr& top, const Domain& d) {
    Problem p;
    domain_ = &d;
    problem_ = &p;
    if (!top.HeadIs("define")) return Error(top.pos, "expected '(define (problem <name>) ...)'");
    if (top.items.size() < 2 || !top.items[1].HeadIs("problem") || top.items[1].items.size() != 2 ||
        top.items[1].items[1].is_list) {
      Position pos = top.items.size() >= 2 ? top.items[1].pos : top.pos;
      return Error(pos, "expected '(problem <name>)'");
    }
    p.name = top.items[1].items[1].word;
    p.objects = d.constants;
    IndexConstants(d);
    for (size_t i = 0; i < p.objects.size(); ++i) objects_.emplace(p.objects[i].name, i);
    bool seen_goal = false, seen_init = false, seen_objects = false;
    const SExpr* init_sec = nullptr;
    const SExpr* goal_sec = nullptr;
    for (size_t i = 2; i < top.items.size(); ++i) {
      const SExpr& sec = top.items[i];
      if (!sec.is_list || sec.items.empty() || sec.items[0].is_list) {
        return Error(sec.pos, "expected a problem section such as '(:init ...)'");
      }
      const std::string& head = sec.items[0].word;
      if (head == ":domain") {
        if (sec.items.size() != 2 || sec.items[1].is_list) {
          return Error(sec.pos, "expected '(:domain <name>)'");
        }
        p.domain_name = sec.items[1].word;
        if (p.domain_name != d.name) {
          return Error(sec.items[1].pos, absl::StrCat("the problem is for domain '", p.domain_name,
                                                      "', but the domain is '", d.name, "'"));
        }
      } else if (head == ":requirements") {
        for (size_t j = 1; j < sec.items.size(); ++j) {
          const SExpr& r = sec.items[j];
          if (r.is_list || !IsSupportedRequirement(r.word)) {
            return Error(r.pos, absl::StrCat("unsupported requirement '",
                                             r.is_list ? "(...)" : r.word, "'"));
          }
        }
      } else if (head == ":objects") {
        if (seen_objects) return Error(sec.pos, "duplicate ':objects' section");
        seen_objects = true;
        SYM_ASSIGN_OR_RETURN(std::vector<TypedName> names, ParseTypedList(sec, 1, false));
        for (const TypedName& n : names) {
          SYM_RETURN_IF_ERROR(Poll(p.objects.size()));
          if (const Object* existing = FindObject(n.name)) {
            const bool is_constant = FindConstant(n.name) != nullptr;
            if (is_constant && existing->type == n.type) continue;  // re-declared constant
            return Error(n.pos, absl::StrCat("duplicate object '", n.name, "'"));
          }
          objects_.emplace(n.name, p.objects.size());
          p.objects.push_back(Object{n.name, n.type});
        }
      } else if (head == ":init") {
        if (seen_init) return Error(sec.pos, "duplicate ':init' section");
        seen_init = true;
        init_sec = &sec;
      } else if (head == ":goal") {
        if (seen_goal) return Error(sec.pos, "duplicate ':goal' section");
        seen_goal = true;
        if (sec.items.size() != 2) return Error(sec.pos, "expected '(:goal <formula>)'");
        goal_sec = &sec;
      } else if (head == ":metric") {
        // Cost metrics are ignored, like the costs themselves.
      } else if (head == ":constraints") {
        return Error(sec.items[0].pos, "unsupported construct ':constraints'");
      } else {
        return Error(sec.items[0].pos, absl::StrCat("unknown problem section '", head, "'"));
      }
    }
    // Objects may be declared after :init or :goal, so those are read last.
    if (init_sec != nullptr) {
      absl::flat_hash_set<Atom> seen;
      for (size_t j = 1; j < init_sec->items.size(); ++j) {
        SYM_RETURN_IF_ERROR(Poll(j));
        const SExpr& e = init_sec->items[j];
        if (e.HeadIs("=")) continue;  // (= (total-cost) 0)
        bool negated = false;
        const SExpr* atom_expr = &e;
        if (e.HeadIs("not")) {
          if (e.items.size() != 2) return Error(e.pos, "expected '(not <atom>)'");
          negated = true;
          atom_expr = &e.items[1];
        }
        SYM_ASSIGN_OR_RETURN(Formula f, ParseAtom(*atom_expr, {}));
        if (f.kind != FormulaKind::kAtom) return Error(e.pos, "expected a ground atom in :init");
        if (negated) continue;  // closed world: absent atoms are false anyway
        Atom a{f.predicate, f.args, false};
        if (seen.insert(a).second) p.init.push_back(std::move(a));
      }
    }
    if (goal_sec == nullptr) return Error(top.pos, "problem has no ':goal'");
    SYM_ASSIGN_OR_RETURN(p.goal, ParseFormula(goal_sec->items[1], {}));
    problem_ = nullptr;
    domain_ = nullptr;
    return p;
  }

 private:
  struct TypedName {
    std::string name;
    std::string type;
    Position pos;
    Position type_pos;
  };
  using Scope = std::vector<Parameter>;

  // Hash lookups: a problem may have hundreds of thousands of objects, each named many times.
  void IndexConstants(const Domain& d) {
    constants_.clear();
    for (size_t i = 0; i < d.constants.size(); ++i) constants_.emplace(d.constants[i].name, i);
  }
  const Object* FindConstant(absl::string_view n) const {
    auto it = constants_.find(n);
    return it == constants_.end() ? nullptr : &domain_->constants[it->second];
  }
  const Object* FindObject(absl::string_view n) const {
    auto it = objects_.find(n);
    return it == objects_.end() ? nullptr : &problem_->objects[it->second];
  }

  bool TypeKnown(absl::string_view t) const {
    if (t == kRootType) return true;
    for (const TypeDef& def : domain_->types) {
      if (def.name == t) return true;
    }
    return false;
  }

  // `a b - t c - u d`: items from `start`. Variables when `variables`, else names.
  absl::StatusOr<std::vector<TypedName>> ParseTypedList(const SExpr& list, size_t start,
                                                        bool variables, bool check_types = true) {
    std::vector<TypedName> out;
    size_t pending = 0;  // names without a type yet
    for (size_t j = start; j < list.items.size(); ++j) {
      const SExpr& it = list.items[j];
      if (it.is_list) {
        return Error(it.pos, variables ? "expected a variable such as '?x'" : "expected a name");
      }
      if (it.word == "-") {
        if (pending == 0) return Error(it.pos, "'-' without names before it");
        if (j + 1 >= list.items.size()) return Error(it.pos, "'-' without a type after it");
        const SExpr& t = list.items[j + 1];
        if (t.HeadIs("either")) return Error(t.pos, "unsupported construct 'either'");
        if (t.is_list || t.word.empty() || t.word[0] == '?' || t.word == "-") {
          return Error(t.pos, "expected a type name");
        }
        if (check_types && !TypeKnown(t.word)) {
          return Error(t.pos, absl::StrCat("unknown type '", t.word, "'"));
        }
        for (size_t k = out.size() - pending; k < out.size(); ++k) {
          out[k].type = t.word;
          out[k].type_pos = t.pos;
        }
        pending = 0;
        ++j;
        continue;
      }
      bool is_var = !it.word.empty() && it.word[0] == '?';
      if (variables && !is_var) {
        return Error(it.pos, absl::StrCat("expected a variable such as '?x', got '", it.word, "'"));
      }
      if (!variables && (is_var || it.word[0] == ':')) {
        return Error(it.pos, absl::StrCat("expected a name, got '", it.word, "'"));
      }
      if (variables && it.word.size() < 2) return Error(it.pos, "empty variable name '?'");
      out.push_back(TypedName{it.word, std::string(kRootType), it.pos, it.pos});
      ++pending;
    }
    return out;
  }

  absl::Status AppendParams(const std::vector<TypedName>& names, std::vector<Parameter>& params) {
    for (const TypedName& n : names) {
      for (const Parameter& p : params) {
        if (p.name == n.name)
          return Error(n.pos, absl::StrCat("duplicate parameter '", n.name, "'"));
      }
      params.push_back(Parameter{n.name, n.type});
    }
    return absl::OkStatus();
  }

  absl::Status ParseTypes(const SExpr& sec, Domain& d) {
    // Parents may be declared later in the list (or not at all: implicit declaration).
    SYM_ASSIGN_OR_RETURN(std::vector<TypedName> names, ParseTypedList(sec, 1, false, false));
    auto find = [&d](absl::string_view n) -> TypeDef* {
      for (TypeDef& t : d.types) {
        if (t.name == n) return &t;
      }
      return nullptr;
    };
    for (const TypedName& n : names) {
      if (n.name == kRootType) {
        if (n.type != kRootType) return Error(n.pos, "type 'object' cannot have a parent");
        continue;
      }
      if (find(n.name) != nullptr) {
        return Error(n.pos, absl::StrCat("duplicate type '", n.name, "'"));
      }
      TypeDef def{n.name, {}};
      if (n.type != kRootType) def.parents.push_back(n.type);
      d.types.push_back(std::move(def));
    }
    for (const TypedName& n : names) {
      if (n.type != kRootType && find(n.type) == nullptr) {
        d.types.push_back(TypeDef{n.type, {}});  // implicitly declared parent
      }
    }
    // Reject cycles: every type must reach `object` within |types| steps.
    for (const TypedName& n : names) {
      std::string t = n.name;
      for (size_t steps = 0;; ++steps) {
        TypeDef* def = find(t);
        if (def == nullptr || def->parents.empty()) break;
        if (steps > d.types.size()) {
          return Error(n.pos, absl::StrCat("cyclic type hierarchy at '", n.name, "'"));
        }
        t = def->parents[0];
      }
    }
    return absl::OkStatus();
  }

  absl::Status CheckFunctions(const SExpr& sec) {
    // Only the action-cost function is tolerated (and ignored).
    for (size_t j = 1; j < sec.items.size(); ++j) {
      const SExpr& f = sec.items[j];
      if (f.is_list && f.items.size() == 1 && f.items[0].IsWord("total-cost")) continue;
      if (f.IsWord("-") && j + 1 < sec.items.size() && sec.items[j + 1].IsWord("number")) {
        ++j;
        continue;
      }
      return Error(f.pos, "unsupported construct: numeric fluents in ':functions'");
    }
    return absl::OkStatus();
  }

  absl::StatusOr<ActionSchema> ParseAction(const SExpr& sec) {
    ActionSchema a;
    a.pos = sec.pos;
    if (sec.items.size() < 2 || sec.items[1].is_list || sec.items[1].word[0] == ':') {
      return Error(sec.pos, "expected '(:action <name> ...)'");
    }
    a.name = sec.items[1].word;
    bool seen_params = false, seen_pre = false, seen_eff = false;
    for (size_t j = 2; j < sec.items.size(); ++j) {
      const SExpr& key = sec.items[j];
      if (key.is_list || key.word.empty() || key.word[0] != ':') {
        return Error(key.pos, "expected ':parameters', ':precondition' or ':effect'");
      }
      if (j + 1 >= sec.items.size()) {
        return Error(key.pos, absl::StrCat("'", key.word, "' without a value"));
      }
      const SExpr& value = sec.items[j + 1];
      ++j;
      if (key.word == ":parameters") {
        if (seen_params) return Error(key.pos, "duplicate ':parameters'");
        seen_params = true;
        if (!value.is_list) return Error(value.pos, "expected a parameter list '(?x - t ...)'");
        SYM_ASSIGN_OR_RETURN(std::vector<TypedName> names, ParseTypedList(value, 0, true));
        SYM_RETURN_IF_ERROR(AppendParams(names, a.params));
      } else if (key.word == ":precondition") {
        if (seen_pre) return Error(key.pos, "duplicate ':precondition'");
        seen_pre = true;
        SYM_ASSIGN_OR_RETURN(a.precondition, ParseFormula(value, a.params));
      } else if (key.word == ":effect") {
        if (seen_eff) return Error(key.pos, "duplicate ':effect'");
        seen_eff = true;
        SYM_ASSIGN_OR_RETURN(a.effect, ParseEffect(value, a.params));
      } else {
        return Error(key.pos, absl::StrCat("unsupported action field '", key.word, "'"));
      }
    }
    return a;
  }

  // Parses "(vars)" of forall/exists and appends them to a copy of `scope`.
  absl::StatusOr<std::vector<Parameter>> ParseQuantifiedVars(const SExpr& list) {
    if (!list.is_list) return Error(list.pos, "expected a variable list '(?x - t ...)'");
    SYM_ASSIGN_OR_RETURN(std::vector<TypedName> names, ParseTypedList(list, 0, true));
    std::vector<Parameter> vars;
    SYM_RETURN_IF_ERROR(AppendParams(names, vars));
    return vars;
  }

  static Scope Extend(const Scope& scope, const std::vector<Parameter>& vars) {
    Scope s = scope;
    // Inner variables shadow outer ones of the same name: put them first.
    s.insert(s.begin(), vars.begin(), vars.end());
    return s;
  }

  absl::Status CheckTerm(const SExpr& t, const Scope& scope) const {
    if (t.is_list) return Error(t.pos, "expected a variable or an object name");
    if (t.word[0] == '?') {
      for (const Parameter& p : scope) {
        if (p.name == t.word) return absl::OkStatus();
      }
      return Error(t.pos, absl::StrCat("unknown variable '", t.word, "'"));
    }
    if (FindConstant(t.word) != nullptr) return absl::OkStatus();
    if (problem_ != nullptr && FindObject(t.word) != nullptr) return absl::OkStatus();
    return Error(
        t.pos,
        absl::StrCat(problem_ != nullptr ? "unknown object '" : "unknown constant '", t.word, "'"));
  }

  std::string TermType(const std::string& term, const Scope& scope) const {
    if (term[0] == '?') {
      for (const Parameter& p : scope) {
        if (p.name == term) return p.type;
      }
    }
    if (const Object* c = FindConstant(term)) return c->type;
    if (problem_ != nullptr) {
      if (const Object* o = FindObject(term)) return o->type;
    }
    return std::string(kRootType);
  }

  absl::StatusOr<Formula> ParseAtom(const SExpr& e, const Scope& scope) {
    if (!e.is_list || e.items.empty() || e.items[0].is_list) {
      return Error(e.pos, "expected an atom '(<predicate> ...)'");
    }
    const SExpr& head = e.items[0];
    const PredicateDef* pred = domain_->FindPredicate(head.word);
    if (pred == nullptr)
      return Error(head.pos, absl::StrCat("unknown predicate '", head.word, "'"));
    if (pred->params.size() + 1 != e.items.size()) {
      return Error(head.pos, absl::StrCat("predicate '", head.word, "' takes ", pred->params.size(),
                                          " arguments, got ", e.items.size() - 1));
    }
    Formula f;
    f.kind = FormulaKind::kAtom;
    f.pos = e.pos;
    f.predicate = head.word;
    for (size_t j = 1; j < e.items.size(); ++j) {
      SYM_RETURN_IF_ERROR(CheckTerm(e.items[j], scope));
      const std::string& term = e.items[j].word;
      // Objects must fit the parameter type; variables are left to the grounder, which only
      // instantiates them with objects of their own declared type.
      if (term[0] != '?') {
        std::string type = TermType(term, scope);
        const std::string& want = pred->params[j - 1].type;
        if (!domain_->IsSubtype(type, want)) {
          return Error(e.items[j].pos,
                       absl::StrCat("argument ", j, " '", term, "' of '", head.word, "' has type '",
                                    type, "', expected '", want, "'"));
        }
      }
      f.args.push_back(term);
    }
    return f;
  }

  absl::StatusOr<Formula> ParseFormula(const SExpr& e, const Scope& scope) {
    Formula f;
    f.pos = e.pos;
    if (!e.is_list) return Error(e.pos, absl::StrCat("expected a formula, got '", e.word, "'"));
    if (e.items.empty()) return f;  // () is the empty conjunction
    if (e.items[0].is_list) return Error(e.items[0].pos, "expected a predicate or connective");
    const std::string& head = e.items[0].word;
    if (head == "and" || head == "or") {
      f.kind = head == "and" ? FormulaKind::kAnd : FormulaKind::kOr;
      for (size_t j = 1; j < e.items.size(); ++j) {
        SYM_ASSIGN_OR_RETURN(Formula c, ParseFormula(e.items[j], scope));
        f.children.push_back(std::move(c));
      }
      return f;
    }
    if (head == "not") {
      if (e.items.size() != 2) return Error(e.pos, "'not' takes exactly one formula");
      f.kind = FormulaKind::kNot;
      SYM_ASSIGN_OR_RETURN(Formula c, ParseFormula(e.items[1], scope));
      f.children.push_back(std::move(c));
      return f;
    }
    if (head == "imply") {
      if (e.items.size() != 3) return Error(e.pos, "'imply' takes exactly two formulas");
      f.kind = FormulaKind::kImply;
      for (size_t j = 1; j < 3; ++j) {
        SYM_ASSIGN_OR_RETURN(Formula c, ParseFormula(e.items[j], scope));
        f.children.push_back(std::move(c));
      }
      return f;
    }
    if (head == "exists" || head == "forall") {
      if (e.items.size() != 3) {
        return Error(e.pos, absl::StrCat("'", head, "' takes a variable list and a formula"));
      }
      f.kind = head == "exists" ? FormulaKind::kExists : FormulaKind::kForall;
      SYM_ASSIGN_OR_RETURN(f.vars, ParseQuantifiedVars(e.items[1]));
      SYM_ASSIGN_OR_RETURN(Formula c, ParseFormula(e.items[2], Extend(scope, f.vars)));
      f.children.push_back(std::move(c));
      return f;
    }
    if (head == "=") {
      if (e.items.size() != 3) return Error(e.pos, "'=' takes exactly two terms");
      f.kind = FormulaKind::kEquals;
      for (size_t j = 1; j < 3; ++j) {
        SYM_RETURN_IF_ERROR(CheckTerm(e.items[j], scope));
        f.args.push_back(e.items[j].word);
      }
      return f;
    }
    if (head == "<" || head == ">" || head == "<=" || head == ">=") {
      return Error(e.items[0].pos, "unsupported construct: numeric comparison");
    }
    if (head == "when" || head == "increase" || head == "decrease") {
      return Error(e.items[0].pos, absl::StrCat("'", head, "' is not allowed in a formula"));
    }
    return ParseAtom(e, scope);
  }

  absl::StatusOr<Effect> ParseEffect(const SExpr& e, const Scope& scope) {
    Effect eff;
    eff.pos = e.pos;
    if (!e.is_list) return Error(e.pos, absl::StrCat("expected an effect, got '", e.word, "'"));
    if (e.items.empty()) return eff;  // () is the empty effect
    if (e.items[0].is_list) return Error(e.items[0].pos, "expected a predicate or 'and'");
    const std::string& head = e.items[0].word;
    if (head == "and") {
      for (size_t j = 1; j < e.items.size(); ++j) {
        SYM_ASSIGN_OR_RETURN(Effect c, ParseEffect(e.items[j], scope));
        eff.children.push_back(std::move(c));
      }
      return eff;
    }
    if (head == "not") {
      if (e.items.size() != 2) return Error(e.pos, "'not' takes exactly one atom");
      SYM_ASSIGN_OR_RETURN(Formula a, ParseAtom(e.items[1], scope));
      eff.kind = EffectKind::kDelete;
      eff.predicate = std::move(a.predicate);
      eff.args = std::move(a.args);
      return eff;
    }
    if (head == "forall") {
      if (e.items.size() != 3) return Error(e.pos, "'forall' takes a variable list and an effect");
      eff.kind = EffectKind::kForall;
      SYM_ASSIGN_OR_RETURN(eff.vars, ParseQuantifiedVars(e.items[1]));
      SYM_ASSIGN_OR_RETURN(Effect c, ParseEffect(e.items[2], Extend(scope, eff.vars)));
      eff.children.push_back(std::move(c));
      return eff;
    }
    if (head == "when") {
      if (e.items.size() != 3) return Error(e.pos, "'when' takes a condition and an effect");
      eff.kind = EffectKind::kWhen;
      SYM_ASSIGN_OR_RETURN(eff.condition, ParseFormula(e.items[1], scope));
      SYM_ASSIGN_OR_RETURN(Effect c, ParseEffect(e.items[2], scope));
      eff.children.push_back(std::move(c));
      return eff;
    }
    if (head == "increase" || head == "decrease" || head == "assign" || head == "scale-up" ||
        head == "scale-down") {
      if (head == "increase" && e.items.size() == 3 && e.items[1].is_list &&
          e.items[1].items.size() == 1 && e.items[1].items[0].IsWord("total-cost")) {
        eff.kind = EffectKind::kIgnored;
        return eff;
      }
      return Error(e.items[0].pos, "unsupported construct: numeric effect");
    }
    if (head == "or" || head == "exists" || head == "imply" || head == "=") {
      return Error(e.items[0].pos, absl::StrCat("'", head, "' is not allowed in an effect"));
    }
    SYM_ASSIGN_OR_RETURN(Formula a, ParseAtom(e, scope));
    eff.kind = EffectKind::kAdd;
    eff.predicate = std::move(a.predicate);
    eff.args = std::move(a.args);
    return eff;
  }

  // Every kStopPoll items of a long list, asks `stop_` whether to go on.
  absl::Status Poll(size_t item) const {
    if (stop_ == nullptr || item % kStopPoll != 0) return absl::OkStatus();
    return stop_->Check(absl::StrCat("parsing ", source_));
  }
  static constexpr size_t kStopPoll = 4096;

  absl::string_view source_;
  const StopToken* stop_ = nullptr;
  const Domain* domain_ = nullptr;
  const Problem* problem_ = nullptr;
  // Name -> index into domain_->constants and problem_->objects.
  absl::flat_hash_map<std::string, size_t> constants_;
  absl::flat_hash_map<std::string, size_t> objects_;
};

}  // namespace

absl::StatusOr<Domain> ParseDomain(absl::string_view text, absl::string_view source) {
  SYM_ASSIGN_OR_RETURN(SExpr top, ReadSExpr(text, source));
  Parser parser(source);
  return parser.ParseDomain(top);
}

absl::StatusOr<Problem> ParseProblem(absl::string_view text, const Domain& domain,
                                     absl::string_view source, const StopToken& stop) {
  SYM_RETURN_IF_ERROR(stop.Check("reading the problem"));
  SYM_ASSIGN_OR_RETURN(SExpr top, ReadSExpr(text, source));
  Parser parser(source, &stop);
  return parser.ParseProblem(top, domain);
}

}  // namespace symbolizer::pddl
