// Named value types shared by every layer: typed objects, ground atoms and literals, ground
// actions. These are the boundary form (grounding replies, wire messages, PDDL text, CLI
// output); search works on the dense ids of a TaskInfo instead.
#ifndef SYMBOLIZER_CORE_TASK_ATOM_H_
#define SYMBOLIZER_CORE_TASK_ATOM_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace symbolizer {

// The root type of every PDDL type hierarchy; untyped objects have it.
inline constexpr absl::string_view kRootType = "object";

struct Object {
  std::string name;
  std::string type = std::string(kRootType);

  friend bool operator==(const Object&, const Object&) = default;
  friend auto operator<=>(const Object&, const Object&) = default;
};

// A ground atom, or a literal when `negated` (goal literals such as (not (clear c))).
struct Atom {
  std::string predicate;
  std::vector<std::string> args;
  bool negated = false;

  // "(on a b)", "(not (clear c))", "(handempty)".
  std::string ToString() const;
  // The same atom without negation.
  Atom Positive() const { return Atom{predicate, args, false}; }

  friend bool operator==(const Atom&, const Atom&) = default;
  friend auto operator<=>(const Atom&, const Atom&) = default;
  template <typename H>
  friend H AbslHashValue(H h, const Atom& a) {
    return H::combine(std::move(h), a.predicate, a.args, a.negated);
  }
};

// A ground action: an action schema name applied to object names.
struct GroundAction {
  std::string name;
  std::vector<std::string> args;

  // "(unstack a b)".
  std::string ToString() const;

  friend bool operator==(const GroundAction&, const GroundAction&) = default;
  friend auto operator<=>(const GroundAction&, const GroundAction&) = default;
  template <typename H>
  friend H AbslHashValue(H h, const GroundAction& a) {
    return H::combine(std::move(h), a.name, a.args);
  }
};

// Parses "(on a b)", "(not (on a b))", "on(a, b)" and "on a b". Names are lower-cased, as PDDL
// names are case-insensitive. INVALID_ARGUMENT with the offending text on failure.
absl::StatusOr<Atom> ParseAtom(absl::string_view text);
// Parses "(unstack a b)", "unstack(a, b)" and "unstack a b"; lower-cased like ParseAtom.
absl::StatusOr<GroundAction> ParseGroundAction(absl::string_view text);

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_TASK_ATOM_H_
