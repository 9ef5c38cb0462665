// The one subtype test over a list of type declarations, shared by Vocabulary and pddl::Domain.
#ifndef SYMBOLIZER_CORE_TASK_TYPE_HIERARCHY_H_
#define SYMBOLIZER_CORE_TASK_TYPE_HIERARCHY_H_

#include <vector>

#include "absl/strings/string_view.h"
#include "core/task/vocabulary.h"

namespace symbolizer {

// True when `type` is `ancestor` or one of its (transitive) subtypes in `types`. Every type is an
// `object`. Terminates on cyclic declarations.
bool IsSubtypeIn(const std::vector<TypeDef>& types, absl::string_view type,
                 absl::string_view ancestor);

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_TASK_TYPE_HIERARCHY_H_
