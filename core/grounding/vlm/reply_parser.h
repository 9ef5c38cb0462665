// Parsing structured VLM replies back into objects, atoms and goal literals, and re-checking them
// against the vocabulary, because providers drop schema keywords silently and some servers do not
// constrain decoding at all (VLM_APIS.md §4.6).
//
// Policy: a reply that is not JSON or does not have the schema's top-level shape is an error
// (INTERNAL: the provider broke its structured-output contract). Individual bad items are dropped
// with a diagnostic, keeping the rest: unknown predicate or type, wrong arity, an argument that is
// not a known object or has the wrong type, an object name that is not a PDDL name, duplicates,
// atoms naming one object twice (such as (on a a)), and goal literals asserted both positive and
// negated (both are dropped: the goal would be unsatisfiable).
#ifndef SYMBOLIZER_CORE_GROUNDING_VLM_REPLY_PARSER_H_
#define SYMBOLIZER_CORE_GROUNDING_VLM_REPLY_PARSER_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/task/atom.h"
#include "core/task/vocabulary.h"
#include "nlohmann/json.hpp"

namespace symbolizer::vlm {

struct ParsedObjects {
  std::vector<Object> objects;
  std::vector<std::string> diagnostics;
};
absl::StatusOr<ParsedObjects> ParseObjectsReply(absl::string_view text,
                                                const Vocabulary& vocabulary);

struct ParsedAtoms {
  std::vector<Atom> atoms;
  std::vector<std::string> diagnostics;
};
// `literals`: goal literals (items carry "negated").
absl::StatusOr<ParsedAtoms> ParseAtomsReply(absl::string_view text, const Vocabulary& vocabulary,
                                            const std::vector<Object>& objects, bool literals);

// The JSON answer, in the schemas' shapes, for known objects / atoms: the assistant turns of
// in-context examples.
nlohmann::json ObjectsAnswer(const std::vector<Object>& objects);
// Only `predicates` appear (all of them, empty where nothing holds), in that order.
nlohmann::json AtomsAnswer(const Vocabulary& vocabulary, const std::vector<std::string>& predicates,
                           const std::vector<Atom>& atoms, bool literals);

// The reply as a JSON object (a Markdown fence around it is tolerated); INTERNAL when it is not
// JSON or not an object.
absl::StatusOr<nlohmann::json> ParseReplyJson(absl::string_view text);

// Lower-cased, trimmed, inner spaces as '_'; empty when the result is not a PDDL name.
std::string NormalizeName(absl::string_view name);

}  // namespace symbolizer::vlm

#endif  // SYMBOLIZER_CORE_GROUNDING_VLM_REPLY_PARSER_H_
