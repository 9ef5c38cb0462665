// The sprite worlds: PDDLGym dynamics with PDDLGym's look. Each compiled task wraps a PddlTask
// (legal actions, successors and ground truth come from the PDDL model, unchanged) and adds a
// 2D renderer: sprite-blocks (blocks.pddl), sprite-hanoi and sprite-hanoi-color (hanoi.pddl).
// A spec with an empty domain gets PDDLGym's domain; a given domain must have the predicates
// the renderer draws.
#ifndef SYMBOLIZER_SIM_SPRITE_SPRITE_WORLDS_H_
#define SYMBOLIZER_SIM_SPRITE_SPRITE_WORLDS_H_

#include <memory>
#include <vector>

#include "sim/pddl/pddl_world.h"
#include "sim/world/world.h"

namespace symbolizer::sim {

enum class SpriteKind { kBlocks, kHanoi, kHanoiColor };

class SpriteWorld final : public World {
 public:
  explicit SpriteWorld(SpriteKind kind) : kind_(kind) {}
  // all_atoms, as for world "pddl".
  OptionSchema options() const override { return PddlWorldOptions::Schema(); }
  // PDDLGym's blocks.pddl or hanoi.pddl.
  absl::string_view BuiltinDomain() const override;

 private:
  absl::StatusOr<std::shared_ptr<const WorldTask>> DoCompile(
      const TaskSpec& spec, const Options& options, const CompileBudget& budget) const override;

  SpriteKind kind_;
};

// The world's example tasks (domain text filled in).
std::vector<TaskSpec> SpriteWorldExamples(SpriteKind kind);

// Registers sprite-blocks, sprite-hanoi and sprite-hanoi-color.
void RegisterSpriteWorlds(WorldRegistry& registry);

}  // namespace symbolizer::sim

#endif  // SYMBOLIZER_SIM_SPRITE_SPRITE_WORLDS_H_
