// JSON form of a named state, the exchange format of grounding replies, fixtures and the CLI:
//   {"objects":[{"name":"a","type":"block"}], "atoms":["(on a b)", "(clear a)"]}
// Reading checks every object type and atom against a Vocabulary. No exceptions.
#ifndef SYMBOLIZER_CORE_PDDL_STATE_JSON_H_
#define SYMBOLIZER_CORE_PDDL_STATE_JSON_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/task/atom.h"
#include "core/task/vocabulary.h"
#include "nlohmann/json.hpp"

namespace symbolizer::pddl {

struct NamedState {
  std::vector<Object> objects;
  std::vector<Atom> atoms;  // positive
  friend bool operator==(const NamedState&, const NamedState&) = default;
};

nlohmann::json StateToJson(const NamedState& state);
std::string StateToJsonText(const NamedState& state);  // compact, deterministic

// INVALID_ARGUMENT for malformed JSON, missing or mistyped fields, an unknown type, a duplicate
// object, a negated atom, or an atom CheckAtom rejects (objects plus the vocabulary's
// constants). Names are lower-cased; a missing "type" means `object`.
absl::StatusOr<NamedState> StateFromJson(const nlohmann::json& j, const Vocabulary& vocabulary);
absl::StatusOr<NamedState> StateFromJsonText(absl::string_view text, const Vocabulary& vocabulary);

}  // namespace symbolizer::pddl

#endif  // SYMBOLIZER_CORE_PDDL_STATE_JSON_H_
