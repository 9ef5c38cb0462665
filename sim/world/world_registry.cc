#include "sim/world/world.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace symbolizer::sim {

void WorldRegistry::Register(WorldEntry entry) {
  worlds_[entry.name] = entry.make();
  entries_.push_back(std::move(entry));
}

absl::StatusOr<const World*> WorldRegistry::Find(absl::string_view name) const {
  auto it = worlds_.find(name);
  if (it != worlds_.end()) return it->second.get();
  std::vector<std::string> names;
  for (const WorldEntry* e : List()) names.push_back(e->name);
  return absl::NotFoundError(
      absl::StrCat("unknown world '", name, "'; known worlds: ", absl::StrJoin(names, ", ")));
}

std::vector<const WorldEntry*> WorldRegistry::List() const {
  std::vector<const WorldEntry*> out;
  for (const WorldEntry& e : entries_) out.push_back(&e);
  std::sort(out.begin(), out.end(),
            [](const WorldEntry* a, const WorldEntry* b) { return a->name < b->name; });
  return out;
}

}  // namespace symbolizer::sim
