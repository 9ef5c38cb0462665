// Prompt text and message building shared by every VLM request (grounding stages, successor
// prediction, the planning baselines' plan and state-scoring requests), so the wording of a task
// lives in one place and example turns and the query always use the same text.
#ifndef SYMBOLIZER_CORE_GROUNDING_VLM_PROMPTS_H_
#define SYMBOLIZER_CORE_GROUNDING_VLM_PROMPTS_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/grounding/vlm/provider.h"
#include "core/grounding/vlm/schema.h"
#include "core/task/atom.h"
#include "core/task/observation.h"
#include "core/task/vocabulary.h"

namespace symbolizer::vlm {

// The grounding system prompt: domain-agnostic, schema-bound, exhaustive.
extern const char kGroundingSystemPrompt[];
// The planning baselines' system prompt.
extern const char kPlanningSystemPrompt[];

// "a - block, b - block, ..." (objects, then domain constants); "(none)" when empty.
std::string ObjectList(const std::vector<Object>& objects, const Vocabulary& vocabulary);
// One "(pred ?x - t ...)" line per named predicate.
std::string PredicateList(const Vocabulary& vocabulary, const std::vector<std::string>& names);
// One "(action ?x - t ...)" line per action of the domain.
std::string ActionList(const Vocabulary& vocabulary);
// The domain's types as offered to the model (the root type only for untyped domains).
std::string TypeList(const Vocabulary& vocabulary);
// "(on a b) (clear a)"; "(nothing)" when empty.
std::string AtomsLine(const std::vector<Atom>& atoms);

// Task texts; each is used verbatim for example turns and for the query.
std::string ObjectsTaskText(const Vocabulary& vocabulary);
std::string AtomsTaskText(const Vocabulary& vocabulary, const std::vector<Object>& objects,
                          const std::vector<std::string>& predicates);
std::string GoalTaskText(const Vocabulary& vocabulary, const std::vector<Object>& objects,
                         const std::vector<std::string>& predicates,
                         const std::string& instruction);
std::string SuccessorTaskText(const Vocabulary& vocabulary, const std::vector<Object>& objects,
                              const std::vector<std::string>& predicates,
                              const std::vector<Atom>& atoms, const GroundAction& action);
// Direct planning: the domain's actions, the objects, the goal; the observation follows.
std::string PlanTaskText(const Vocabulary& vocabulary, const std::vector<Object>& objects,
                         const std::string& goal);
// State scoring: the state's atoms (and, when given, its image) against the goal.
std::string StateScoreTaskText(const Vocabulary& vocabulary, const std::vector<Object>& objects,
                               const std::vector<Atom>& state, const std::string& goal);

Message UserText(std::string text);
// A user turn: the task text, then the observation parts.
Message UserWithObservation(const std::string& text, std::vector<Part> observation);
// An assistant turn answering with `answer` as compact JSON.
Message AssistantJson(const json& answer);

// A prompt with the schema in the provider's primary dialect and, where it has one, the same
// schema in the fallback dialect; `make_schema` builds the schema in a given dialect.
template <typename MakeSchema>
Prompt MakePrompt(const Provider& provider, std::string system, std::string schema_name,
                  MakeSchema&& make_schema) {
  Prompt prompt;
  prompt.system = std::move(system);
  prompt.schema_name = std::move(schema_name);
  prompt.schema = make_schema(provider.dialect());
  if (auto fallback = provider.fallback_dialect()) prompt.fallback_schema = make_schema(*fallback);
  return prompt;
}

// An observation as prompt parts: its image prepared for the model (decoded, scaled so neither
// side exceeds `max_image_side`, re-encoded), or its text. INVALID_ARGUMENT when it has neither
// or the image does not decode.
absl::StatusOr<std::vector<Part>> ObservationParts(const Observation& observation,
                                                   int max_image_side);

}  // namespace symbolizer::vlm

#endif  // SYMBOLIZER_CORE_GROUNDING_VLM_PROMPTS_H_
