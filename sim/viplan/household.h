// ViPlan Household support: a seeded scene generator that completes a task's initial state
// (ViPlan takes the real one from an iGibson scene, so its task files give only part of it) and
// the English text observation of a household state.
//
// The generator adds, in this order, and never removes anything the task states:
//  1. Placement: every movable object that is not held, not inside a container and not on top
//     of anything is put on top of a support drawn from `seed`. Supports are the objects that
//     are neither movable nor containers (furniture such as table_1, sink_1); when there are
//     none, the containers. Placements that are goal atoms are never drawn (the goal must not
//     hold by construction). With no admissible support the object stays on the floor.
//  2. Agent position: when no (reachable ?o) is given, the agent starts next to one object drawn
//     from `seed` among those not inside a closed container; as after (navigate-to ?o), that
//     object is reachable, and so are its contents when it is an open container.
// Nothing becomes held or open that the task did not say. The same (task, seed) always gives
// the same initial state.
#ifndef SYMBOLIZER_SIM_VIPLAN_HOUSEHOLD_H_
#define SYMBOLIZER_SIM_VIPLAN_HOUSEHOLD_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/pddl/pddl.h"
#include "core/task/atom.h"
#include "core/task/vocabulary.h"

namespace symbolizer::sim::viplan {

// Appends the generated atoms to problem.init (see the rules above).
void CompleteHouseholdInit(const pddl::Domain& domain, uint64_t seed, pddl::Problem& problem);

// `problem` (completed) as PDDL text: its objects without the domain's constants, its :init and
// its goal formula unchanged. Parses back to the same problem, so a plan can be checked against
// the completed initial state with any PDDL tool.
std::string WriteHouseholdProblem(const pddl::Domain& domain, const pddl::Problem& problem);

// "Objects: ... / cabinet_1 is closed. / bowl_1 is inside cabinet_1. / ... / Your hand is empty.
// / Within reach: sink_1." One sentence per line, in a fixed order.
std::string DescribeHousehold(const Vocabulary& vocabulary, const std::vector<Object>& objects,
                              const std::vector<Atom>& atoms);

}  // namespace symbolizer::sim::viplan

#endif  // SYMBOLIZER_SIM_VIPLAN_HOUSEHOLD_H_
