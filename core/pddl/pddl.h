// The lifted PDDL model (domain and problem) and its parser. Supported: STRIPS, typing with
// hierarchies, constants, negative preconditions, equality, and the ADL subset used by the
// project's data (and, or, not, imply, exists, forall, when); action costs are accepted and
// ignored. Everything else is rejected with "<source>:<line>:<col>: <message>" so a user can fix
// the file. Names are case-insensitive and lower-cased.
#ifndef SYMBOLIZER_CORE_PDDL_PDDL_H_
#define SYMBOLIZER_CORE_PDDL_PDDL_H_

#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/pddl/sexpr.h"
#include "core/task/atom.h"
#include "core/task/vocabulary.h"
#include "core/util/deadline.h"

namespace symbolizer::pddl {

enum class FormulaKind { kTrue, kAtom, kEquals, kNot, kAnd, kOr, kImply, kExists, kForall };

// A lifted formula. Terms (args) are variable names ("?x") or object/constant names.
struct Formula {
  FormulaKind kind = FormulaKind::kTrue;
  std::string predicate;          // kAtom
  std::vector<std::string> args;  // kAtom, kEquals (two terms)
  std::vector<Parameter> vars;    // kExists, kForall
  std::vector<Formula> children;  // kNot (1), kAnd, kOr, kImply (2), kExists/kForall (1)
  Position pos;
};

enum class EffectKind { kAnd, kAdd, kDelete, kForall, kWhen, kIgnored };

// A lifted effect. kIgnored stands for cost bookkeeping such as (increase (total-cost) 1).
struct Effect {
  EffectKind kind = EffectKind::kAnd;
  std::string predicate;          // kAdd, kDelete
  std::vector<std::string> args;  // kAdd, kDelete
  std::vector<Parameter> vars;    // kForall
  Formula condition;              // kWhen
  std::vector<Effect> children;   // kAnd; kForall and kWhen have exactly one
  Position pos;
};

struct ActionSchema {
  std::string name;
  std::vector<Parameter> params;
  Formula precondition;
  Effect effect;
  Position pos;
};

struct Domain {
  std::string name;
  std::vector<std::string> requirements;  // as written, e.g. ":typing"
  std::vector<TypeDef> types;             // declared (and implicitly declared parent) types
  std::vector<PredicateDef> predicates;
  std::vector<Object> constants;
  std::vector<ActionSchema> actions;

  // Types, predicates, action signatures and constants, without preconditions or effects.
  Vocabulary vocabulary() const;
  const ActionSchema* FindAction(absl::string_view name) const;
  const PredicateDef* FindPredicate(absl::string_view name) const;
  // True when `type` is `ancestor` or one of its transitive subtypes.
  bool IsSubtype(absl::string_view type, absl::string_view ancestor) const;
};

struct Problem {
  std::string name;
  std::string domain_name;      // as written in (:domain ...)
  std::vector<Object> objects;  // the domain constants first, then the problem objects
  std::vector<Atom> init;       // positive atoms; negative init literals are dropped (closed world)
  Formula goal;

  // The goal as literals when it is a conjunction of literals (or a single literal, or empty).
  std::optional<std::vector<Atom>> GoalLiterals() const;
  const Object* FindObject(absl::string_view name) const;
};

absl::StatusOr<Domain> ParseDomain(absl::string_view text, absl::string_view source = "domain");
// Polls `stop` while reading objects and init atoms (a problem may have 100,000s of them).
absl::StatusOr<Problem> ParseProblem(absl::string_view text, const Domain& domain,
                                     absl::string_view source = "problem",
                                     const StopToken& stop = {});

// "(on ?x b)" style rendering of a lifted formula, for messages.
std::string FormulaToString(const Formula& f);

}  // namespace symbolizer::pddl

#endif  // SYMBOLIZER_CORE_PDDL_PDDL_H_
