// The Bullet physics worlds: `bullet-blocks` (4-operator blocksworld, PDDLGym style) and
// `bullet-hanoi` (towers of Hanoi, PDDLGym style). Both take a PDDL problem as their scene
// description (the built-in domain is used when the spec's domain is empty), build the physical
// layout from its initial atoms, and reject atoms they cannot realise with INVALID_ARGUMENT.
// Skills run as kinematic transfers followed by a Bullet settle; see physics_task.h and
// docs/physics.md for the tolerances.
#ifndef SYMBOLIZER_SIM_BULLET_BULLET_WORLDS_H_
#define SYMBOLIZER_SIM_BULLET_BULLET_WORLDS_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "sim/bullet/physics_task.h"
#include "sim/world/world.h"

namespace symbolizer::sim::bullet {

// Built-in domains: the 4-operator blocksworld without a robot argument (PDDLGym's
// blocks_operator_actions style), the same with a robot argument and action-literal
// preconditions (PDDLGym's blocks.pddl style, chosen when the problem declares a `robot`), and
// hanoi (PDDLGym's hanoi_operator_actions style: `(smaller ?x ?y)` means y is smaller than x).
// They live in sim/data/bullet/, sim/data/pddlgym/ and sim/data/pddl/.
absl::string_view BlocksDomain();
absl::string_view BlocksRobotDomain();
absl::string_view HanoiDomain();

// Options (TaskSpec::options_json): the view options of physics_task.h, plus max_settle_steps,
// and for bullet-blocks place_offset (a sloppy gripper, to provoke instability).
OptionSchema BulletBlocksOptions();
OptionSchema BulletHanoiOptions();

// Compile as the worlds do (options read from spec.options_json), ...
absl::StatusOr<std::shared_ptr<const PhysicsTask>> CompileBulletBlocks(const TaskSpec& spec);
absl::StatusOr<std::shared_ptr<const PhysicsTask>> CompileBulletHanoi(const TaskSpec& spec);
// ... or with options already read against the schemas above, within `budget` (the parse and
// the grounding stop at its deadline and respect its task limits).
absl::StatusOr<std::shared_ptr<const PhysicsTask>> CompileBulletBlocks(
    const TaskSpec& spec, const Options& options, const CompileBudget& budget = {});
absl::StatusOr<std::shared_ptr<const PhysicsTask>> CompileBulletHanoi(
    const TaskSpec& spec, const Options& options, const CompileBudget& budget = {});

// Generated problems (deterministic): `num_blocks` blocks named by colour where possible, spread
// over `num_towers` towers, goal a single tower in the reverse name order; and `num_disks` disks
// on the first of `num_pegs` pegs, goal the same tower on the last peg.
std::string BlocksProblem(int num_blocks, int num_towers);
std::string HanoiProblem(int num_disks, int num_pegs = 3);

std::vector<TaskSpec> BulletBlocksExamples();
std::vector<TaskSpec> BulletHanoiExamples();

}  // namespace symbolizer::sim::bullet

namespace symbolizer::sim {
// Registers "bullet-blocks" and "bullet-hanoi" (called by sim/worlds.cc).
void RegisterBulletWorlds(WorldRegistry& registry);
}  // namespace symbolizer::sim

#endif  // SYMBOLIZER_SIM_BULLET_BULLET_WORLDS_H_
