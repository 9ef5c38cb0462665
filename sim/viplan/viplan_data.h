// ViPlan's domains and "simple" splits embedded in the binary, so the ViPlan worlds have
// built-in domains and example problems without reading files at run time.
#ifndef SYMBOLIZER_SIM_VIPLAN_VIPLAN_DATA_H_
#define SYMBOLIZER_SIM_VIPLAN_VIPLAN_DATA_H_

#include <string>
#include <vector>

#include "absl/strings/string_view.h"

namespace symbolizer::sim::viplan {

struct NamedProblem {
  std::string name;  // file name without .pddl, e.g. "simple_problem_3"
  std::string pddl;
};

// blocksworld/domain.pddl: moveBlock(?b ?c) with forall/when effects, columns and blocks.
absl::string_view ViplanBlocksDomain();
// household/domain.pddl (iGibson-based ADL domain).
absl::string_view ViplanHouseholdDomain();
// blocksworld/problems/simple/simple_problem_{0..24}, in index order.
std::vector<NamedProblem> ViplanBlocksSimpleProblems();
// household/simple/*.pddl, by file name.
std::vector<NamedProblem> ViplanHouseholdSimpleProblems();

}  // namespace symbolizer::sim::viplan

#endif  // SYMBOLIZER_SIM_VIPLAN_VIPLAN_DATA_H_
