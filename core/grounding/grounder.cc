#include "core/grounding/grounder.h"

#include "core/util/status_macros.h"

namespace symbolizer {

absl::StatusOr<GroundedState> Grounder::GroundState(const Vocabulary& vocabulary,
                                                    const Observation& observation,
                                                    const CallContext& call) {
  SYM_ASSIGN_OR_RETURN(GroundedState objects, GroundObjects(vocabulary, observation, call));
  SYM_ASSIGN_OR_RETURN(GroundedState state,
                       GroundAtoms(vocabulary, observation, objects.objects, call));
  state.usage.vlm_calls += objects.usage.vlm_calls;
  state.usage.cache_hits += objects.usage.cache_hits;
  state.usage.prompt_tokens += objects.usage.prompt_tokens;
  state.usage.completion_tokens += objects.usage.completion_tokens;
  state.diagnostics.insert(state.diagnostics.begin(), objects.diagnostics.begin(),
                           objects.diagnostics.end());
  return state;
}

}  // namespace symbolizer
