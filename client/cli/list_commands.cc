#include "client/cli/list_commands.h"

#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/strings/str_format.h"
#include "client/channel.h"
#include "client/cli/flags.h"
#include "client/planner_client.h"
#include "client/simulator_client.h"
#include "core/grounding/grounder_factory.h"
#include "core/grounding/vlm/provider.h"
#include "core/search/search.h"
#include "nlohmann/json.hpp"
#include "sim/world/world.h"

namespace symbolizer::cli {
namespace {

struct Entry {
  std::string name;
  std::string description;
  OptionSchema options;
};

// One line per entry, each option indented below it; or a JSON array.
int Print(const std::vector<Entry>& entries) {
  if (absl::GetFlag(FLAGS_format) == "json") {
    nlohmann::json out = nlohmann::json::array();
    for (const Entry& e : entries) {
      nlohmann::json options = nlohmann::json::array();
      for (const OptionSpec& o : e.options) {
        options.push_back({{"name", o.name}, {"accepts", DescribeType(o)}, {"doc", o.doc}});
      }
      out.push_back({{"name", e.name}, {"description", e.description}, {"options", options}});
    }
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  size_t width = 0;
  for (const Entry& e : entries) width = std::max(width, e.name.size());
  for (const Entry& e : entries) {
    std::cout << absl::StrFormat("%-*s  %s\n", static_cast<int>(width), e.name, e.description);
    for (const OptionSpec& o : e.options) {
      std::cout << absl::StrFormat("%*s  %s (%s): %s\n", static_cast<int>(width) + 2, "", o.name,
                                   DescribeType(o), o.doc);
    }
  }
  return 0;
}

template <typename RegistryType>
std::vector<Entry> EntriesOf(const RegistryType& registry) {
  std::vector<Entry> entries;
  for (const auto& e : registry.entries()) entries.push_back({e.name, e.doc, e.options});
  return entries;
}

// The listing of `remote` when `address` is set (a running service's), else `local`.
template <typename Remote, typename Local>
int List(const char* command, const std::string& address, Remote remote, Local local) {
  if (address.empty()) return Print(local());
  absl::StatusOr<std::vector<Entry>> entries = remote(ChannelTo(address));
  if (!entries.ok()) {
    std::cerr << "symbolizer " << command << ": " << entries.status().message() << "\n";
    return 2;
  }
  return Print(*entries);
}

}  // namespace

int RunEnginesCommand(int argc, char** argv) {
  if (int code = ParseCommandOrExit(argc, argv, "engines",
                                    "usage: symbolizer engines [--planner ADDR] [--format json]\n");
      code >= 0) {
    return code;
  }
  auto to_entries = [](const std::vector<EngineInfo>& engines) {
    std::vector<Entry> entries;
    for (const EngineInfo& e : engines) entries.push_back({e.name, e.description, e.options});
    return entries;
  };
  return List(
      "engines", absl::GetFlag(FLAGS_planner),
      [&](auto channel) -> absl::StatusOr<std::vector<Entry>> {
        client::PlannerClient planner(channel);
        absl::StatusOr<std::vector<EngineInfo>> engines = planner.ListEngines(DeadlineFromFlags());
        if (!engines.ok()) return engines.status();
        return to_entries(*engines);
      },
      [&] { return to_entries(ListEngines()); });
}

int RunWorldsCommand(int argc, char** argv) {
  if (int code = ParseCommandOrExit(argc, argv, "worlds",
                                    "usage: symbolizer worlds [--sim ADDR] [--format json]\n");
      code >= 0) {
    return code;
  }
  const std::vector<std::string> sims = absl::GetFlag(FLAGS_sim);
  return List(
      "worlds", sims.empty() ? std::string() : sims.front(),
      [&](auto channel) -> absl::StatusOr<std::vector<Entry>> {
        client::SimulatorClient simulator(channel);
        absl::StatusOr<std::vector<client::WorldDescription>> worlds =
            simulator.ListWorlds(DeadlineFromFlags());
        if (!worlds.ok()) return worlds.status();
        std::vector<Entry> entries;
        for (const auto& w : *worlds) entries.push_back({w.name, w.description, w.options});
        return entries;
      },
      [] {
        sim::WorldRegistry registry;
        sim::RegisterBuiltinWorlds(registry);
        std::vector<Entry> entries;
        for (const sim::WorldEntry* w : registry.List()) {
          entries.push_back({w->name, w->description, w->options});
        }
        return entries;
      });
}

int RunProvidersCommand(int argc, char** argv) {
  if (int code = ParseCommandOrExit(argc, argv, "providers",
                                    "usage: symbolizer providers [--format json]\n");
      code >= 0) {
    return code;
  }
  std::vector<Entry> entries;
  for (const vlm::ProviderEntry& p : vlm::ProviderRegistry().entries()) {
    entries.push_back({p.name,
                       absl::StrFormat("%s; key from %s%s", p.doc, p.api_key_env,
                                       p.hosted_host.empty() ? " if the server wants one" : ""),
                       p.options});
  }
  return Print(entries);
}

int RunGroundersCommand(int argc, char** argv) {
  if (int code = ParseCommandOrExit(argc, argv, "grounders",
                                    "usage: symbolizer grounders [--format json]\n");
      code >= 0) {
    return code;
  }
  return Print(EntriesOf(GrounderBackends()));
}

}  // namespace symbolizer::cli
