// `symbolizer execute`: closed-loop execution on a simulated robot. The planner's
// ExecutionService plans and monitors; the robot's true world is a separate simulator task with
// a disturbance model (client/simulated_robot.h); each step's observation is the true state's
// rendered image (or text), grounded by the configured grounder. Prints each step (action,
// disturbance, divergence, replan), the outcome and whether the goal truly holds; --gif draws
// the true trajectory with replans marked by a red frame.
// Exit code: 0 the goal truly holds, 1 it does not (FAILED, cancelled, or a false GOAL_REACHED),
// 2 bad input or error.
#ifndef SYMBOLIZER_CLIENT_CLI_EXECUTE_COMMAND_H_
#define SYMBOLIZER_CLIENT_CLI_EXECUTE_COMMAND_H_

namespace symbolizer::cli {

int RunExecuteCommand(int argc, char** argv);

}  // namespace symbolizer::cli

#endif  // SYMBOLIZER_CLIENT_CLI_EXECUTE_COMMAND_H_
