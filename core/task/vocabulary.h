// The lifted vocabulary of a domain: types with supertypes, predicates and action signatures
// with typed parameters, and constants. It is everything the grounder and the planner may know
// about a domain; action preconditions and effects are deliberately absent (the simulator owns
// them).
#ifndef SYMBOLIZER_CORE_TASK_VOCABULARY_H_
#define SYMBOLIZER_CORE_TASK_VOCABULARY_H_

#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "core/task/atom.h"

namespace symbolizer {

struct TypeDef {
  std::string name;
  // Direct supertypes; empty means `object`. (PDDL's `(either ...)` is not supported.)
  std::vector<std::string> parents;
  friend bool operator==(const TypeDef&, const TypeDef&) = default;
};

struct Parameter {
  std::string name;  // "?x"
  std::string type = std::string(kRootType);
  friend bool operator==(const Parameter&, const Parameter&) = default;
};

struct PredicateDef {
  std::string name;
  std::vector<Parameter> params;
  friend bool operator==(const PredicateDef&, const PredicateDef&) = default;
};

// An action's name and typed parameters only.
struct ActionDef {
  std::string name;
  std::vector<Parameter> params;
  friend bool operator==(const ActionDef&, const ActionDef&) = default;
};

// Objects by name, for checks that look many names up (a task may have 100,000s of objects).
// Borrows the vectors it is built from.
class ObjectTable {
 public:
  // `objects` first, then `constants` not already among them.
  ObjectTable(const std::vector<Object>& objects, const std::vector<Object>& constants);
  const Object* Find(absl::string_view name) const;

 private:
  absl::flat_hash_map<absl::string_view, const Object*> by_name_;
};

struct Vocabulary {
  std::string domain_name;
  std::vector<TypeDef> types;  // `object` is implicit and need not be listed
  std::vector<PredicateDef> predicates;
  std::vector<ActionDef> actions;
  std::vector<Object> constants;

  // True when `type` is `ancestor` or one of its (transitive) subtypes. Every type is an object.
  bool IsSubtype(absl::string_view type, absl::string_view ancestor) const;
  const PredicateDef* FindPredicate(absl::string_view name) const;
  const ActionDef* FindAction(absl::string_view name) const;
  bool HasType(absl::string_view name) const;
  // Every type name, `object` first, then in declaration order.
  std::vector<std::string> TypeNames() const;
  // `objects` without the domain's constants (which grounded problems do not list).
  std::vector<Object> WithoutConstants(std::vector<Object> objects) const;

  // OK when `atom` names a known predicate with the right arity and every argument is one of
  // `objects` (or a constant) whose type fits the parameter. INVALID_ARGUMENT naming the problem
  // otherwise.
  absl::Status CheckAtom(const Atom& atom, const std::vector<Object>& objects) const;
  // The same with a table built once (ObjectTable(objects, constants)) for many atoms.
  absl::Status CheckAtom(const Atom& atom, const ObjectTable& objects) const;

  // What the PDDL parser guarantees of a domain, for vocabularies that arrive by other paths
  // (grounding RPCs): declared types only (parents, parameters, constants), no cyclic type
  // hierarchy, no duplicate type, predicate, action, parameter or constant. INVALID_ARGUMENT
  // naming the first problem.
  absl::Status Validate() const;
  // What the parser guarantees of a problem's objects: names non-empty and unique (also against
  // the constants, unless re-declared with the same type), types declared.
  absl::Status ValidateObjects(const std::vector<Object>& objects) const;

  friend bool operator==(const Vocabulary&, const Vocabulary&) = default;
};

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_TASK_VOCABULARY_H_
