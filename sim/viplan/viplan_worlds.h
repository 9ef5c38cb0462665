// ViPlan-style worlds. viplan-blocks: ViPlan's moveBlock/column Blocksworld (conditional
// effects) with an image observation of coloured blocks in labelled columns. viplan-household:
// ViPlan's ADL household domain with a seeded completion of the partial initial state
// (household.h) and text observations. Both wrap a PddlTask for their dynamics; an empty
// domain gets ViPlan's.
#ifndef SYMBOLIZER_SIM_VIPLAN_VIPLAN_WORLDS_H_
#define SYMBOLIZER_SIM_VIPLAN_VIPLAN_WORLDS_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "sim/pddl/pddl_world.h"
#include "sim/world/world.h"

namespace symbolizer::sim {

class ViplanBlocksWorld final : public World {
 public:
  // all_atoms, as for world "pddl".
  OptionSchema options() const override { return PddlWorldOptions::Schema(); }
  // ViPlan's blocksworld/domain.pddl.
  absl::string_view BuiltinDomain() const override;

 private:
  absl::StatusOr<std::shared_ptr<const WorldTask>> DoCompile(
      const TaskSpec& spec, const Options& options, const CompileBudget& budget) const override;
};

class ViplanHouseholdWorld final : public World {
 public:
  // all_atoms, and the seed of the scene completion.
  OptionSchema options() const override;
  // ViPlan's household/domain.pddl.
  absl::string_view BuiltinDomain() const override;

 private:
  absl::StatusOr<std::shared_ptr<const WorldTask>> DoCompile(
      const TaskSpec& spec, const Options& options, const CompileBudget& budget) const override;
};

// The simple splits: ViPlan Blocksworld simple_problem_0..24 and the 5 household tasks.
std::vector<TaskSpec> ViplanBlocksExamples();
std::vector<TaskSpec> ViplanHouseholdExamples();

// Registers viplan-blocks and viplan-household.
void RegisterViplanWorlds(WorldRegistry& registry);

}  // namespace symbolizer::sim

#endif  // SYMBOLIZER_SIM_VIPLAN_VIPLAN_WORLDS_H_
