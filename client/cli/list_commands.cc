#include "client/cli/list_commands.h"

#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/strings/match.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/channel.h"
#include "client/cli/flags.h"
#include "client/grounding_client.h"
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

// The worlds of the simulator at `address` (its ListWorlds), or of this build when it is empty.
absl::StatusOr<std::vector<client::WorldDescription>> WorldsOf(const std::string& address) {
  if (!address.empty()) {
    return client::SimulatorClient(ChannelTo(address)).ListWorlds(DeadlineFromFlags());
  }
  sim::WorldRegistry registry;
  sim::RegisterBuiltinWorlds(registry);
  std::vector<client::WorldDescription> worlds;
  for (const sim::WorldEntry* w : registry.List()) {
    worlds.push_back({w->name, w->description, w->options, w->domain_pddl});
  }
  return worlds;
}

// The built-in domain of world `name`, as PDDL text (or a JSON object with name and text).
int PrintBuiltinDomain(const std::vector<client::WorldDescription>& worlds,
                       const std::string& name) {
  std::vector<std::string> names;
  for (const client::WorldDescription& w : worlds) {
    names.push_back(w.name);
    if (w.name != name) continue;
    if (w.domain_pddl.empty()) {
      std::cerr << "symbolizer worlds: world '" << name
                << "' has no built-in domain: its tasks bring their own (plan --domain FILE)\n";
      return 2;
    }
    if (absl::GetFlag(FLAGS_format) == "json") {
      std::cout << nlohmann::json{{"name", w.name}, {"domain_pddl", w.domain_pddl}}.dump(2) << "\n";
    } else {
      std::cout << w.domain_pddl << (absl::EndsWith(w.domain_pddl, "\n") ? "" : "\n");
    }
    return 0;
  }
  std::cerr << "symbolizer worlds: unknown world '" << name
            << "'; known worlds: " << absl::StrJoin(names, ", ") << "\n";
  return 2;
}

int RunWorldsCommand(int argc, char** argv) {
  if (int code = ParseCommandOrExit(
          argc, argv, "worlds",
          "usage: symbolizer worlds [--sim ADDR] [--domain WORLD] [--format json]\n"
          "  lists the worlds (of a running simulator with --sim); --domain WORLD prints that\n"
          "  world's built-in domain, the one it plans with when a request gives none\n");
      code >= 0) {
    return code;
  }
  const std::vector<std::string> sims = absl::GetFlag(FLAGS_sim);
  absl::StatusOr<std::vector<client::WorldDescription>> worlds =
      WorldsOf(sims.empty() ? std::string() : sims.front());
  if (!worlds.ok()) {
    std::cerr << "symbolizer worlds: " << worlds.status().message() << "\n";
    return 2;
  }
  if (const std::string name = absl::GetFlag(FLAGS_domain); !name.empty()) {
    return PrintBuiltinDomain(*worlds, name);
  }
  std::vector<Entry> entries;
  for (const client::WorldDescription& w : *worlds) {
    entries.push_back({w.name, w.description, w.options});
  }
  return Print(entries);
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

// What a running grounding service grounds with: one "key  value" line per field its backend
// uses, or a JSON object of every field.
int PrintGrounderDescription(const GrounderDescription& d) {
  if (absl::GetFlag(FLAGS_format) == "json") {
    std::cout << nlohmann::json{{"backend", d.backend},
                                {"provider", d.provider},
                                {"model", d.model},
                                {"base_url", d.base_url},
                                {"drop_atom_rate", d.noise.drop_atom_rate},
                                {"spurious_atom_rate", d.noise.spurious_atom_rate},
                                {"noise_seed", d.noise.seed}}
                     .dump(2)
              << "\n";
    return 0;
  }
  std::cout << "backend             " << d.backend << "\n";
  if (d.backend == "vlm") {
    std::cout << "provider            " << d.provider << "\n"
              << "model               " << d.model << "\n"
              << "base_url            " << d.base_url << "\n";
  }
  if (d.backend == "noisy") {
    std::cout << "drop_atom_rate      " << d.noise.drop_atom_rate << "\n"
              << "spurious_atom_rate  " << d.noise.spurious_atom_rate << "\n"
              << "noise_seed          " << d.noise.seed << "\n";
  }
  return 0;
}

int RunGroundersCommand(int argc, char** argv) {
  if (int code = ParseCommandOrExit(
          argc, argv, "grounders",
          "usage: symbolizer grounders [--grounder ADDR] [--format json]\n"
          "  lists the grounding backends; with --grounder ADDR (a grounder or a planner, which\n"
          "  proxies its grounder), what that running service grounds with\n");
      code >= 0) {
    return code;
  }
  const std::string address = absl::GetFlag(FLAGS_grounder);
  if (address.empty()) return Print(EntriesOf(GrounderBackends()));
  absl::StatusOr<GrounderDescription> description =
      client::GroundingClient(ChannelTo(address)).Describe(DeadlineFromFlags());
  if (!description.ok()) {
    std::cerr << "symbolizer grounders: " << description.status().message() << "\n";
    return 2;
  }
  return PrintGrounderDescription(*description);
}

}  // namespace symbolizer::cli
