// Runs one execution on a SimulatedRobot: the loop `symbolizer execute` and `symbolizer eval
// execution` share. Closed loop: the robot executes the session's next action, observes, and
// reports until the session ends. Open loop: the first plan is executed blindly, nothing is
// reported. Either way the result says whether the goal truly holds in the robot's world.
#ifndef SYMBOLIZER_CLIENT_ROBOT_RUN_H_
#define SYMBOLIZER_CLIENT_ROBOT_RUN_H_

#include <functional>
#include <string>

#include "absl/status/statusor.h"
#include "client/execution_client.h"
#include "client/simulated_robot.h"

namespace symbolizer::client {

// One executed action (closed loop: and the session's answer to its report).
struct RunStep {
  size_t step = 0;
  // 0: the look right after the action; k > 0: the k-th further look the session asked for
  // (ExecuteResponse.look_again), with no action executed in between.
  int look = 0;
  GroundAction action;
  SimulatedRobot::Executed executed;
  std::string noise;                              // what the robot's noise model changed
  const Observation* seen = nullptr;              // the true state's observation after it
  const v1::ExecuteResponse* response = nullptr;  // null in open loop
};
// Called after every step (closed loop: after every look); an error stops the run.
using StepCallback = std::function<absl::Status(const RunStep&)>;

struct RunResult {
  v1::SessionStatus status = v1::SESSION_STATUS_UNSPECIFIED;  // closed loop: the final status
  std::string reason;
  int executed = 0;  // actions the robot executed
  int looks = 0;     // observations reported (closed loop)
  int replans = 0;
  double replan_seconds = 0;  // search time of all replans
  bool goal_truly_holds = false;
};

// Executes `plan` blindly on `robot`.
absl::StatusOr<RunResult> RunOpenLoop(const v1::Plan& plan, SimulatedRobot& robot,
                                      const Deadline& deadline, const StepCallback& on_step);

// Drives `session`, whose first response was `opened`, until it ends.
absl::StatusOr<RunResult> RunClosedLoop(ExecutionClient& session, v1::ExecuteResponse opened,
                                        SimulatedRobot& robot, const Deadline& deadline,
                                        const StepCallback& on_step);

}  // namespace symbolizer::client

#endif  // SYMBOLIZER_CLIENT_ROBOT_RUN_H_
