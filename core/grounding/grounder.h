// The grounding interface: observation -> typed objects -> well-typed atoms, goal text -> goal
// literals, and (optionally) successor prediction. Backends: `oracle` (the simulator's ground
// truth carried by the observation, with optional seeded noise) and the VLM providers
// (structured output over HTTP). Every backend's reply is re-checked against the vocabulary.
#ifndef SYMBOLIZER_CORE_GROUNDING_GROUNDER_H_
#define SYMBOLIZER_CORE_GROUNDING_GROUNDER_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/task/atom.h"
#include "core/task/observation.h"
#include "core/task/vocabulary.h"
#include "core/util/call_context.h"

namespace symbolizer {

// What a grounding call cost; summed by callers into stats and metrics.
struct GroundingUsage {
  int64_t vlm_calls = 0;
  int64_t cache_hits = 0;
  int64_t prompt_tokens = 0;
  int64_t completion_tokens = 0;

  GroundingUsage& operator+=(const GroundingUsage& more) {
    vlm_calls += more.vlm_calls;
    cache_hits += more.cache_hits;
    prompt_tokens += more.prompt_tokens;
    completion_tokens += more.completion_tokens;
    return *this;
  }
};

struct GroundedState {
  std::vector<Object> objects;
  std::vector<Atom> atoms;
  GroundingUsage usage;
  // Items a backend dropped from its reply, and why (e.g. "dropped (on a a): ...").
  std::vector<std::string> diagnostics;
};

struct GroundedGoal {
  std::vector<Atom> literals;  // negated ones are (not ...)
  GroundingUsage usage;
  std::vector<std::string> diagnostics;  // as GroundedState::diagnostics
};

// Every call takes the CallContext of the request it serves (deadline, request id).
class Grounder {
 public:
  virtual ~Grounder() = default;
  // Stage 1: the objects in view, each typed with one of the vocabulary's types.
  virtual absl::StatusOr<GroundedState> GroundObjects(const Vocabulary& vocabulary,
                                                      const Observation& observation,
                                                      const CallContext& call) = 0;
  // Stage 2: the atoms that hold, whose arguments are only names of `objects` of fitting type.
  virtual absl::StatusOr<GroundedState> GroundAtoms(const Vocabulary& vocabulary,
                                                    const Observation& observation,
                                                    const std::vector<Object>& objects,
                                                    const CallContext& call) = 0;
  // Both stages.
  virtual absl::StatusOr<GroundedState> GroundState(const Vocabulary& vocabulary,
                                                    const Observation& observation,
                                                    const CallContext& call);
  // Goal literals for `goal_text` over `objects`. `observation` may be empty.
  virtual absl::StatusOr<GroundedGoal> GroundGoal(const Vocabulary& vocabulary,
                                                  const std::vector<Object>& objects,
                                                  const std::string& goal_text,
                                                  const Observation& observation,
                                                  const CallContext& call) = 0;
  // The state after `action`, predicted from `atoms` (UNIMPLEMENTED where unsupported).
  virtual absl::StatusOr<GroundedState> PredictSuccessor(const Vocabulary& vocabulary,
                                                         const std::vector<Object>& objects,
                                                         const std::vector<Atom>& atoms,
                                                         const GroundAction& action,
                                                         const CallContext& call) = 0;
};

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_GROUNDING_GROUNDER_H_
