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
#include "core/search/search.h"
#include "nlohmann/json.hpp"
#include "sim/world/world.h"

namespace symbolizer::cli {
namespace {

struct Entry {
  std::string name;
  std::string description;
};

int Print(const std::vector<Entry>& entries) {
  if (absl::GetFlag(FLAGS_format) == "json") {
    nlohmann::json out = nlohmann::json::array();
    for (const Entry& e : entries) out.push_back({{"name", e.name}, {"description", e.description}});
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  size_t width = 0;
  for (const Entry& e : entries) width = std::max(width, e.name.size());
  for (const Entry& e : entries) {
    std::cout << absl::StrFormat("%-*s  %s\n", static_cast<int>(width), e.name, e.description);
  }
  return 0;
}

// Parses flags; returns an exit code >= 0 when the command should stop.
int Parse(int argc, char** argv, const char* usage) {
  bool help = false;
  absl::StatusOr<std::vector<std::string>> positional = ParseCommandFlags(argc, argv, &help);
  if (help) {
    std::cout << usage;
    return 0;
  }
  if (!positional.ok() || !positional->empty()) {
    std::cerr << (positional.ok() ? absl::string_view("unexpected argument")
                              : positional.status().message())
              << "\n" << usage;
    return 2;
  }
  return -1;
}

}  // namespace

int RunEnginesCommand(int argc, char** argv) {
  if (int code = Parse(argc, argv, "usage: symbolizer engines [--planner ADDR] [--format json]\n");
      code >= 0) {
    return code;
  }
  std::vector<Entry> entries;
  if (const std::string address = absl::GetFlag(FLAGS_planner); !address.empty()) {
    client::PlannerClient planner(client::MakeChannel(address));
    absl::StatusOr<std::vector<EngineInfo>> engines = planner.ListEngines(DeadlineFromFlags());
    if (!engines.ok()) {
      std::cerr << "symbolizer engines: " << engines.status().message() << "\n";
      return 2;
    }
    for (const EngineInfo& e : *engines) entries.push_back({e.name, e.description});
  } else {
    for (const EngineInfo& e : ListEngines()) entries.push_back({e.name, e.description});
  }
  return Print(entries);
}

int RunWorldsCommand(int argc, char** argv) {
  if (int code = Parse(argc, argv, "usage: symbolizer worlds [--sim ADDR] [--format json]\n");
      code >= 0) {
    return code;
  }
  std::vector<Entry> entries;
  if (const std::vector<std::string> sims = absl::GetFlag(FLAGS_sim); !sims.empty()) {
    client::SimulatorClient simulator(client::MakeChannel(sims.front()));
    absl::StatusOr<std::vector<client::WorldDescription>> worlds =
        simulator.ListWorlds(DeadlineFromFlags());
    if (!worlds.ok()) {
      std::cerr << "symbolizer worlds: " << worlds.status().message() << "\n";
      return 2;
    }
    for (const auto& w : *worlds) entries.push_back({w.name, w.description});
  } else {
    sim::WorldRegistry registry;
    sim::RegisterBuiltinWorlds(registry);
    for (const sim::WorldEntry* w : registry.List()) entries.push_back({w->name, w->description});
  }
  return Print(entries);
}

}  // namespace symbolizer::cli
