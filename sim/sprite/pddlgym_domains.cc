// PDDLGym's blocks.pddl and hanoi.pddl (tomsilver/pddlgym, MIT licence, data only), verbatim in
// sim/data/pddlgym/ and embedded in the binary.
#include "sim/sprite/pddlgym_problems.h"
#include "sim/sym_sim_data.h"

namespace symbolizer::sim::sprite {

absl::string_view PddlgymBlocksDomain() { return data::EmbeddedFile("pddlgym/blocks.pddl"); }
absl::string_view PddlgymHanoiDomain() { return data::EmbeddedFile("pddlgym/hanoi.pddl"); }

}  // namespace symbolizer::sim::sprite
