// `symbolizer plan`: plan a task through the planner service (--planner ADDR) or through all
// three services started in-process on loopback ports (the embedded default), and print the
// outcome, the plan, whether it was validated, and the statistics (text or JSON).
// Exit code: 0 solved, 1 no plan (unsolvable, budget, time limit), 2 bad input or error.
#ifndef SYMBOLIZER_CLIENT_CLI_PLAN_COMMAND_H_
#define SYMBOLIZER_CLIENT_CLI_PLAN_COMMAND_H_

namespace symbolizer::cli {

int RunPlanCommand(int argc, char** argv);

}  // namespace symbolizer::cli

#endif  // SYMBOLIZER_CLIENT_CLI_PLAN_COMMAND_H_
