// One registry for every extension point: engines, worlds, grounder backends, VLM providers,
// evaluation suites. An entry is a name, a one-line doc, a typed option schema and a factory;
// each component registers itself in its own file, and one list per kind (Register*Builtins)
// calls those functions explicitly (no static initialisers). Listings, help texts and the
// ListEngines / ListWorlds RPCs are generated from the entries, so they cannot drift.
#ifndef SYMBOLIZER_CORE_REGISTRY_REGISTRY_H_
#define SYMBOLIZER_CORE_REGISTRY_REGISTRY_H_

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/string_view.h"
#include "core/registry/options.h"

namespace symbolizer {

// Help text for one component: its doc, then one indented line per option.
std::string DescribeComponent(absl::string_view name, absl::string_view doc,
                              const OptionSchema& options);

// What every registered component has. A kind with more to say per entry (a world's example
// tasks, a provider's API key variable) derives its entry type from this one.
template <typename Product, typename... Args>
struct Component {
  using Factory = std::function<absl::StatusOr<std::unique_ptr<Product>>(const Options&, Args...)>;
  std::string name;
  std::string doc;  // one line, shown by listings
  OptionSchema options;
  Factory make;
};

template <typename EntryType>
class RegistryOf {
 public:
  using Entry = EntryType;

  // `kind` names the entries in messages ("engine", "world").
  explicit RegistryOf(std::string kind) : kind_(std::move(kind)) {}

  // A second entry of the same name is a programming error and aborts.
  void Add(Entry entry) {
    if (Find(entry.name) != nullptr) {
      std::fprintf(stderr, "registry: %s '%s' registered twice\n", kind_.c_str(),
                   entry.name.c_str());
      std::abort();
    }
    auto at = std::lower_bound(entries_.begin(), entries_.end(), entry.name,
                               [](const Entry& e, const std::string& n) { return e.name < n; });
    entries_.insert(at, std::move(entry));
  }

  const Entry* Find(absl::string_view name) const {
    for (const Entry& e : entries_) {
      if (e.name == name) return &e;
    }
    return nullptr;
  }
  // INVALID_ARGUMENT naming the known entries.
  absl::StatusOr<const Entry*> Get(absl::string_view name) const {
    if (const Entry* e = Find(name)) return e;
    return absl::InvalidArgumentError(absl::StrCat("unknown ", kind_, " '", name, "'; known ",
                                                   kind_, "s: ", absl::StrJoin(Names(), ", ")));
  }
  // Sorted by name.
  const std::vector<Entry>& entries() const { return entries_; }
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const Entry& e : entries_) names.push_back(e.name);
    return names;
  }
  const std::string& kind() const { return kind_; }

  // Looks `name` up, reads `options` against its schema and calls its factory.
  template <typename... Args>
  auto Create(absl::string_view name, const std::map<std::string, std::string>& options,
              Args&&... args) const -> decltype(std::declval<Entry>().make(Options(), args...)) {
    absl::StatusOr<const Entry*> entry = Get(name);
    if (!entry.ok()) return entry.status();
    absl::StatusOr<Options> read =
        Options::FromText((*entry)->options, options, absl::StrCat(kind_, " ", name));
    if (!read.ok()) return read.status();
    return (*entry)->make(*read, std::forward<Args>(args)...);
  }
  // The same with options as a JSON object.
  template <typename... Args>
  auto CreateFromJson(absl::string_view name, absl::string_view options_json, Args&&... args) const
      -> decltype(std::declval<Entry>().make(Options(), args...)) {
    absl::StatusOr<const Entry*> entry = Get(name);
    if (!entry.ok()) return entry.status();
    absl::StatusOr<Options> read =
        Options::FromJson((*entry)->options, options_json, absl::StrCat(kind_, " ", name));
    if (!read.ok()) return read.status();
    return (*entry)->make(*read, std::forward<Args>(args)...);
  }

 private:
  std::string kind_;
  std::vector<Entry> entries_;
};

template <typename Product, typename... Args>
using Registry = RegistryOf<Component<Product, Args...>>;

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_REGISTRY_REGISTRY_H_
