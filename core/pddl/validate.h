// An independent plan validator: replays a plan by interpreting the lifted domain directly (not
// the grounded model), so it can check the grounder and report why a step fails, including
// steps outside the reachable action space.
#ifndef SYMBOLIZER_CORE_PDDL_VALIDATE_H_
#define SYMBOLIZER_CORE_PDDL_VALIDATE_H_

#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/pddl/pddl.h"
#include "core/task/atom.h"

namespace symbolizer::pddl {

// OK when every step is applicable in turn from the problem's init and the final state
// satisfies the goal. INVALID_ARGUMENT for a malformed step (unknown action or object, wrong
// arity or type): "step 2 (pick-up z): unknown object 'z'". FAILED_PRECONDITION for an
// inapplicable step, naming it (1-based) and its unmet precondition literals:
// "step 3 of 4 (stack a b): unmet precondition (clear b)", or for a final state that misses the
// goal: "after 4 steps the goal does not hold: unmet (on b a)".
absl::Status ValidatePlan(const Domain& domain, const Problem& problem,
                          absl::Span<const GroundAction> plan);

// The atoms that hold after applying `action` in `state` (a set of positive atoms), or the
// same errors as ValidatePlan (without the step prefix). `state` is sorted on return.
absl::StatusOr<std::vector<Atom>> ApplyLifted(const Domain& domain, const Problem& problem,
                                              const std::vector<Atom>& state,
                                              const GroundAction& action);

// Whether `action` is applicable in `state`, by the lifted semantics (false for malformed).
bool ApplicableLifted(const Domain& domain, const Problem& problem, const std::vector<Atom>& state,
                      const GroundAction& action);

}  // namespace symbolizer::pddl

#endif  // SYMBOLIZER_CORE_PDDL_VALIDATE_H_
