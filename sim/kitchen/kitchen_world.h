// The `kitchen` world: a tabletop kitchen built from primitives (surfaces such as counter,
// stove and sink; vessels such as braiser, pot and pan; lids; food items), with a PDDL domain
// of our own (on / in / holding / handempty / open / closed; pick, place, open, close) and the
// same physics backing as the Bullet worlds: placements settle in Bullet, the atoms are read
// back from the settled geometry, and the scene is software-rendered in 3D.
#ifndef SYMBOLIZER_SIM_KITCHEN_KITCHEN_WORLD_H_
#define SYMBOLIZER_SIM_KITCHEN_KITCHEN_WORLD_H_

#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "sim/bullet/physics_task.h"
#include "sim/world/world.h"

namespace symbolizer::sim::kitchen {

// The built-in domain (used when the spec's domain is empty). Types: surface and vessel are
// places; food and lid are items. (lidof ?l ?v) is static. sim/data/kitchen/kitchen.pddl.
absl::string_view KitchenDomain();

// Compiles a kitchen problem. Options: the view options of sim/bullet/physics_task.h.
// INVALID_ARGUMENT for atoms the kitchen cannot realise (an item in two places, a closed vessel
// whose lid is elsewhere, more items than the places hold, ...).
absl::StatusOr<std::shared_ptr<const bullet::PhysicsTask>> CompileKitchen(const TaskSpec& spec);

// Example tasks: "pick up the braiser lid", "put the carrot in the pot", "put the tomato in the
// braiser and close it".
std::vector<TaskSpec> KitchenExamples();

}  // namespace symbolizer::sim::kitchen

namespace symbolizer::sim {
// Registers "kitchen" (called by sim/worlds.cc).
void RegisterKitchenWorlds(WorldRegistry& registry);
}  // namespace symbolizer::sim

#endif  // SYMBOLIZER_SIM_KITCHEN_KITCHEN_WORLD_H_
