// `symbolizer`: the command-line client. Subcommands are dispatched from one table; each lives
// in client/cli/<name>_command.{h,cc} as `int Run<Name>Command(int argc, char** argv)` (argv[0]
// is the subcommand name) and shares its flags through client/cli/flags.h; `eval` lives with the
// evaluation harness in client/eval.
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "client/channel.h"
#include "client/cli/execute_command.h"
#include "client/cli/flags.h"
#include "client/cli/ground_command.h"
#include "client/cli/list_commands.h"
#include "client/cli/plan_command.h"
#include "client/cli/render_command.h"
#include "client/eval/eval_command.h"
#include "core/util/build_info.h"

namespace {

// Loads the channel-security flags (and their files) once, up front; false (reason on stderr)
// when they do not add up. Every channel a command opens is then secured by what was loaded
// (cli::UseChannelSecurity, cli::ChannelTo).
bool ConfigureChannelSecurity(const char* command) {
  absl::StatusOr<symbolizer::client::ChannelSecurity> security =
      symbolizer::cli::ChannelSecurityFromFlags();
  if (!security.ok()) {
    std::cerr << "symbolizer " << command << ": " << security.status().message() << "\n";
    return false;
  }
  // The embedded servers are plaintext loopback; TLS towards them could only fail later.
  if (security->tls && absl::GetFlag(FLAGS_planner).empty() && absl::GetFlag(FLAGS_sim).empty() &&
      absl::GetFlag(FLAGS_grounder).empty()) {
    std::cerr << "symbolizer " << command
              << ": TLS flags secure connections to running services; give --planner, --sim or "
                 "--grounder\n";
    return false;
  }
  symbolizer::cli::UseChannelSecurity(*std::move(security));
  return true;
}

struct Command {
  const char* name;
  const char* description;
  int (*run)(int argc, char** argv);
  // True for commands that read flags without parsing argv themselves: main's parse errors are
  // then fatal (exit 2). Other commands parse (and report) again, possibly after rewriting
  // their own aliases, so main's attempt only pre-fills values.
  bool main_parses = false;
};

constexpr Command kCommands[] = {
    {"plan", "plan a PDDL task through the planner service (embedded by default)",
     symbolizer::cli::RunPlanCommand, false},
    {"engines", "list the search engines", symbolizer::cli::RunEnginesCommand, false},
    {"worlds", "list the simulated worlds, or print one's built-in domain",
     symbolizer::cli::RunWorldsCommand, false},
    {"providers", "list the VLM providers (wire formats)", symbolizer::cli::RunProvidersCommand,
     false},
    {"grounders", "list the grounding backends, or describe a running grounder",
     symbolizer::cli::RunGroundersCommand, false},
    {"render", "render states or a plan as images", symbolizer::cli::RunRenderCommand, true},
    {"ground", "ground an observation into objects and atoms", symbolizer::cli::RunGroundCommand,
     false},
    {"execute", "execute a plan on a simulated robot, monitoring and replanning (closed loop)",
     symbolizer::cli::RunExecuteCommand, false},
    {"eval", "run an evaluation suite", symbolizer::cli::RunEvalCommand, false},
};

int Usage(std::ostream& out, int code) {
  out << "usage: symbolizer <command> [flags]   (symbolizer <command> --help for its flags)\n"
      << "       symbolizer --version\n\n";
  for (const Command& c : kCommands) out << "  " << c.name << "\t" << c.description << "\n";
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return Usage(std::cerr, 2);
  if (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "help") == 0 ||
      std::strcmp(argv[1], "-h") == 0) {
    return Usage(std::cout, 0);
  }
  if (std::strcmp(argv[1], "--version") == 0 || std::strcmp(argv[1], "version") == 0) {
    std::cout << symbolizer::VersionText("symbolizer") << "\n";
    return 0;
  }
  for (const Command& c : kCommands) {
    if (std::strcmp(argv[1], c.name) != 0) continue;
    // Flags are parsed here for every command (parsing again is idempotent); unknown flags and
    // bad values are usage errors (exit 2), never absl's exit(1).
    bool help = false;
    absl::StatusOr<std::vector<std::string>> positional =
        symbolizer::cli::ParseCommandFlags(argc - 1, argv + 1, &help);
    if (c.main_parses && !help && !positional.ok()) {
      std::cerr << "symbolizer " << c.name << ": " << positional.status().message() << "\n";
      return 2;
    }
    if (!help && !ConfigureChannelSecurity(c.name)) return 2;
    return c.run(argc - 1, argv + 1);
  }
  std::cerr << "symbolizer: unknown command '" << argv[1] << "'\n";
  return Usage(std::cerr, 2);
}
