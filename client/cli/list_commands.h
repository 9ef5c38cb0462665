// `symbolizer engines` and `symbolizer worlds`: the search engines and worlds with one-line
// descriptions, from this binary (default) or from a running service (--planner / --sim).
#ifndef SYMBOLIZER_CLIENT_CLI_LIST_COMMANDS_H_
#define SYMBOLIZER_CLIENT_CLI_LIST_COMMANDS_H_

namespace symbolizer::cli {

int RunEnginesCommand(int argc, char** argv);
int RunWorldsCommand(int argc, char** argv);

}  // namespace symbolizer::cli

#endif  // SYMBOLIZER_CLIENT_CLI_LIST_COMMANDS_H_
