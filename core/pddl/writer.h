// PDDL problem text from named objects, init atoms and goal literals: how the planner pipeline
// turns a grounded observation into a problem a world can compile. The output parses back
// (ParseProblem) to the same objects, init and goal literals.
#ifndef SYMBOLIZER_CORE_PDDL_WRITER_H_
#define SYMBOLIZER_CORE_PDDL_WRITER_H_

#include <string>
#include <vector>

#include "absl/strings/string_view.h"
#include "core/task/atom.h"

namespace symbolizer::pddl {

// Objects are written in the given order, consecutive objects of one type sharing a "- type"
// tag; negated goal literals as (not ...). Names are written as given: they must be valid PDDL
// names (Vocabulary::CheckAtom and the grounders ensure that). Negated init atoms are skipped
// (closed world).
std::string WriteProblem(absl::string_view domain_name, absl::string_view problem_name,
                         const std::vector<Object>& objects, const std::vector<Atom>& init,
                         const std::vector<Atom>& goal);

// True when `name` is a PDDL name this project's parser reads back as itself: non-empty,
// lower case, starts with a letter, then letters, digits, '-' or '_'.
bool IsPddlName(absl::string_view name);

}  // namespace symbolizer::pddl

#endif  // SYMBOLIZER_CORE_PDDL_WRITER_H_
