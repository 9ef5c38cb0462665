// Explicit registration of every world this build has. Each world family provides one
// Register*Worlds function; the build defines HAVE_<LIB> for the families it compiled.
#include "sim/world/world.h"

namespace symbolizer::sim {

void RegisterPddlWorlds(WorldRegistry& registry);
void RegisterSpriteWorlds(WorldRegistry& registry);
void RegisterBulletWorlds(WorldRegistry& registry);
void RegisterKitchenWorlds(WorldRegistry& registry);
void RegisterViplanWorlds(WorldRegistry& registry);

void RegisterBuiltinWorlds([[maybe_unused]] WorldRegistry& registry) {
#if HAVE_SYM_PDDL_WORLD
  RegisterPddlWorlds(registry);
#endif
#if HAVE_SYM_SPRITE_WORLDS
  RegisterSpriteWorlds(registry);
#endif
#if HAVE_SYM_BULLET_WORLDS
  RegisterBulletWorlds(registry);
#endif
#if HAVE_SYM_KITCHEN_WORLD
  RegisterKitchenWorlds(registry);
#endif
#if HAVE_SYM_VIPLAN_WORLDS
  RegisterViplanWorlds(registry);
#endif
}

}  // namespace symbolizer::sim
