// `symbolizer engines|worlds|providers|grounders`: what the registries hold, each entry with its
// one-line description and the options it accepts, from this binary (default) or, for engines
// and worlds, from a running service (--planner / --sim).
#ifndef SYMBOLIZER_CLIENT_CLI_LIST_COMMANDS_H_
#define SYMBOLIZER_CLIENT_CLI_LIST_COMMANDS_H_

namespace symbolizer::cli {

int RunEnginesCommand(int argc, char** argv);
int RunWorldsCommand(int argc, char** argv);
int RunProvidersCommand(int argc, char** argv);
int RunGroundersCommand(int argc, char** argv);

}  // namespace symbolizer::cli

#endif  // SYMBOLIZER_CLIENT_CLI_LIST_COMMANDS_H_
