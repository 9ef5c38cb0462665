#include <utility>

#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"
#include "sim/world/world.h"

namespace symbolizer::sim {

absl::StatusOr<std::shared_ptr<const WorldTask>> World::Compile(const TaskSpec& spec,
                                                                const CompileBudget& budget) const {
  SYM_RETURN_IF_ERROR(budget.stop.Check("starting to compile"));  // a call that is already over
  SYM_ASSIGN_OR_RETURN(
      Options options,
      Options::FromJson(this->options(), spec.options_json,
                        spec.world.empty() ? "world" : absl::StrCat("world ", spec.world)));
  return DoCompile(spec, options, budget);
}

WorldRegistry::WorldRegistry() : components_("world") {}

void WorldRegistry::Register(WorldEntry entry) {
  std::unique_ptr<World> world = entry.make();
  entry.options = world->options();
  entry.domain_pddl = std::string(world->BuiltinDomain());
  components_.Add({entry.name, entry.description, entry.options,
                   [make = entry.make](const Options&) -> absl::StatusOr<std::unique_ptr<World>> {
                     return make();
                   }});
  std::string name = entry.name;
  worlds_.emplace(std::move(name), Registered{std::move(entry), std::move(world)});
}

absl::StatusOr<const World*> WorldRegistry::Find(absl::string_view name) const {
  auto it = worlds_.find(name);
  if (it != worlds_.end()) return it->second.world.get();
  // The registry's message ("unknown world 'x'; known worlds: ..."), as NOT_FOUND: a world is
  // looked up like a resource.
  return absl::NotFoundError(components_.Get(name).status().message());
}

std::vector<const WorldEntry*> WorldRegistry::List() const {
  std::vector<const WorldEntry*> out;
  for (const auto& [name, registered] : worlds_) out.push_back(&registered.entry);
  return out;
}

}  // namespace symbolizer::sim
