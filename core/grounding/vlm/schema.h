// JSON schemas for structured VLM output, built from a domain's lifted vocabulary, in the dialect
// each provider accepts (VLM_APIS.md §2.2, §1.2, §3, §4), plus size measurement and splitting so
// large vocabularies stay inside provider limits.
//
// Shapes (the same for every dialect; only keywords differ):
//   objects: {"objects": [{"name": str, "type": enum(types)}]}
//   atoms:   {"<pred>": [{"a0": enum(names fitting param 0), "a1": ...}], "<0-ary pred>": bool}
//   goal:    like atoms, every item with "negated": bool (0-ary items carry only "negated")
// A predicate with a parameter type that no object has is left out (no atom of it can exist).
#ifndef SYMBOLIZER_CORE_GROUNDING_VLM_SCHEMA_H_
#define SYMBOLIZER_CORE_GROUNDING_VLM_SCHEMA_H_

#include <cstddef>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/task/atom.h"
#include "core/task/vocabulary.h"
#include "nlohmann/json.hpp"

namespace symbolizer::vlm {

using json = nlohmann::json;

enum class Dialect {
  kOpenAiStrict,   // OpenAI strict json_schema: all required, additionalProperties false, $defs ok
  kVllm,           // vLLM (xgrammar/llguidance): like OpenAI, $defs ok
  kLlamaCpp,       // llama.cpp server: inline only (nested $ref broken), no anyOf beside properties
  kOllama,         // Ollama: llama.cpp's converter, grammar buffer <= 1 MiB, inline only
  kMistral,        // Mistral: strict json_schema; keyword support undocumented, so inline only
  kGeminiJson,     // Gemini responseJsonSchema: JSON Schema subset, $defs ok, propertyOrdering
  kGeminiOpenApi,  // Gemini responseSchema: OpenAPI subset, upper-case types, no $ref
};

absl::string_view DialectName(Dialect dialect);

// What a schema costs, measured the way providers count (VLM_APIS.md §2.2): enum values and
// properties are counted with every $ref expanded, since no provider says they count once.
struct SchemaSize {
  size_t bytes = 0;         // compact serialization
  int enum_values = 0;      // total, $refs expanded
  int properties = 0;       // object properties, $refs expanded
  int depth = 0;            // object/array nesting, $refs expanded
  size_t string_chars = 0;  // property names + enum values, $refs expanded
  int largest_enum = 0;     // values in the largest single enum
  size_t largest_enum_chars = 0;
};
SchemaSize MeasureSchema(const json& schema);

// The budget a dialect's schema must fit. Published limits where there are any (OpenAI), and
// conservative figures from the community reports in VLM_APIS.md elsewhere (Gemini publishes
// none; llama.cpp/Ollama are bounded by grammar size).
struct SchemaLimits {
  size_t max_bytes = 0;
  int max_enum_values = 0;
  int max_properties = 0;
  int max_depth = 0;
  size_t max_string_chars = 0;
  int max_single_enum = 0;          // beyond this many values in one enum ...
  size_t max_large_enum_chars = 0;  // ... that enum's strings may total at most this
};
SchemaLimits LimitsFor(Dialect dialect);
// Empty when `size` fits `limits`, else what is exceeded.
std::string ExceededLimits(const SchemaSize& size, const SchemaLimits& limits);

json ObjectsSchema(const Vocabulary& vocabulary, Dialect dialect);

struct AtomsSchemaOptions {
  bool literals = false;     // goal literals: every item carries "negated"
  bool string_args = false;  // fallback: arguments are free strings, checked after parsing
  // Restrict to these predicates (in this order); empty means every predicate.
  std::vector<std::string> predicates;
};
json AtomsSchema(const Vocabulary& vocabulary, const std::vector<Object>& objects, Dialect dialect,
                 const AtomsSchemaOptions& options);

// PDDLGym "action literals": predicates named like an action ('-' and '_' ignored), such as
// (pickup ?x) for action pick-up. They describe choices, not the scene, so are never asked for.
bool IsActionLiteral(const Vocabulary& vocabulary, absl::string_view predicate);

// The predicates AtomsSchema would include: those whose every parameter has a candidate, less
// action literals.
std::vector<std::string> GroundablePredicates(const Vocabulary& vocabulary,
                                              const std::vector<Object>& objects);

// One request's worth of stage-2 schema.
struct AtomsSchemaPart {
  std::vector<std::string> predicates;
  bool string_args = false;
  json schema;
  SchemaSize size;
};
// The full atoms schema when it fits the dialect's limits; otherwise predicates greedily packed
// into as few schemas as fit, and a predicate too large even alone gets free-string arguments
// (validated after parsing). RESOURCE_EXHAUSTED if even that does not fit.
absl::StatusOr<std::vector<AtomsSchemaPart>> PlanAtomsSchemas(const Vocabulary& vocabulary,
                                                              const std::vector<Object>& objects,
                                                              Dialect dialect, bool literals);

// Direct planning (the VLM-planning baseline): {"plan": [action, ...]} in one of three forms,
// from the most to the least constrained:
//   kGroundActions: each item an enum of the task's ground actions, e.g. "(unstack a b)";
//   kLiftedActions: each item {"name": enum(action names), "args": [enum(object names)]};
//   kFreeText:      each item a string "(name arg ...)", checked after parsing.
enum class PlanForm { kGroundActions, kLiftedActions, kFreeText };
absl::string_view PlanFormName(PlanForm form);
json PlanSchema(const Vocabulary& vocabulary, const std::vector<Object>& objects,
                const std::vector<GroundAction>& actions, Dialect dialect, PlanForm form);
// The most constrained form whose schema fits `dialect`'s limits (kFreeText always does).
PlanForm ChoosePlanForm(const Vocabulary& vocabulary, const std::vector<Object>& objects,
                        const std::vector<GroundAction>& actions, Dialect dialect);

// State scoring (the VLM-heuristic baseline): {"steps_to_goal": integer}.
json StateScoreSchema(Dialect dialect);

}  // namespace symbolizer::vlm

#endif  // SYMBOLIZER_CORE_GROUNDING_VLM_SCHEMA_H_
