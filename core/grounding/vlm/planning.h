// The planning baselines' VLM requests, over the same client (wire formats, cache, retries) as
// grounding: direct planning (the model sees the scene, the goal and the domain's actions and
// answers a whole plan in one structured-output call) and state scoring (the model estimates
// the steps from a state to the goal, for a heuristic inside the search). The replies are parsed
// here; judging a plan is the caller's business (replay it in the world).
#ifndef SYMBOLIZER_CORE_GROUNDING_VLM_PLANNING_H_
#define SYMBOLIZER_CORE_GROUNDING_VLM_PLANNING_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/grounding/grounder.h"
#include "core/grounding/vlm/provider.h"
#include "core/grounding/vlm/schema.h"
#include "core/grounding/vlm/vlm_client.h"
#include "core/task/atom.h"
#include "core/task/observation.h"
#include "core/task/vocabulary.h"
#include "core/util/deadline.h"

namespace symbolizer::vlm {

inline constexpr int kDefaultMaxImageSide = 768;

struct PlanQuery {
  const Vocabulary& vocabulary;
  const std::vector<Object>& objects;        // the scene's objects (constants are in vocabulary)
  const std::vector<GroundAction>& actions;  // the task's ground actions: the schema's enum
  const Observation& observation;            // image or text of the scene
  const std::string& goal;                   // instruction, or the goal literals as text
  int max_image_side = kDefaultMaxImageSide;
};

struct PlanPrompt {
  Prompt prompt;
  PlanForm form = PlanForm::kGroundActions;  // of the primary schema (the fallback's may differ)
  PlanForm fallback_form = PlanForm::kGroundActions;
};
// INVALID_ARGUMENT for an observation without image or text, or one that does not decode.
absl::StatusOr<PlanPrompt> BuildPlanPrompt(const PlanQuery& query, const Provider& provider);

// The plan in `text`: an object with a "plan" array of actions, each a string "(name arg ...)"
// or an object {"name", "args"}. Names are lower-cased; actions outside the task are kept (the
// replay rejects them). INTERNAL when the reply is not such an object or an item is neither.
absl::StatusOr<std::vector<GroundAction>> ParsePlanReply(absl::string_view text);

struct PlanAnswer {
  std::vector<GroundAction> plan;
  PlanForm form = PlanForm::kGroundActions;
  GroundingUsage usage;
};
// `spent` (optional) gets the completion's cost added even when its reply is then rejected.
absl::StatusOr<PlanAnswer> RequestPlan(VlmClient& client, const PlanQuery& query,
                                       const Deadline& deadline, GroundingUsage* spent = nullptr);

struct StateScoreQuery {
  const Vocabulary& vocabulary;
  const std::vector<Object>& objects;
  const std::vector<Atom>& state;  // the atoms that hold
  const std::string& goal;
  const Observation* image = nullptr;  // optional rendering of the state, sent with the atoms
  int max_image_side = kDefaultMaxImageSide;
};
absl::StatusOr<Prompt> BuildStateScorePrompt(const StateScoreQuery& query,
                                             const Provider& provider);

// {"steps_to_goal": n}: n >= 0 (a negative estimate counts as 0, a fraction is rounded).
// INTERNAL when the field is missing or not a number.
absl::StatusOr<int64_t> ParseStateScoreReply(absl::string_view text);

struct StateScore {
  int64_t steps_to_goal = 0;
  GroundingUsage usage;
};
absl::StatusOr<StateScore> RequestStateScore(VlmClient& client, const StateScoreQuery& query,
                                             const Deadline& deadline,
                                             GroundingUsage* spent = nullptr);

}  // namespace symbolizer::vlm

#endif  // SYMBOLIZER_CORE_GROUNDING_VLM_PLANNING_H_
