#include "client/robot_run.h"

#include <utility>

#include "core/util/status_macros.h"
#include "proto/convert/convert.h"

namespace symbolizer::client {

absl::StatusOr<RunResult> RunOpenLoop(const v1::Plan& plan, SimulatedRobot& robot,
                                      const Deadline& deadline, const StepCallback& on_step) {
  RunResult result;
  for (const v1::Action& wire : plan.actions()) {
    RunStep step;
    step.step = static_cast<size_t>(result.executed++);
    step.action = convert::FromProto(wire);
    SYM_ASSIGN_OR_RETURN(step.executed, robot.Execute(step.action, deadline));
    SYM_ASSIGN_OR_RETURN(Observation seen, robot.Observe(deadline, nullptr));
    step.seen = &seen;
    if (on_step) SYM_RETURN_IF_ERROR(on_step(step));
  }
  result.goal_truly_holds = robot.GoalHolds();
  return result;
}

absl::StatusOr<RunResult> RunClosedLoop(ExecutionClient& session, v1::ExecuteResponse opened,
                                        SimulatedRobot& robot, const Deadline& deadline,
                                        const StepCallback& on_step) {
  RunResult result;
  v1::ExecuteResponse response = std::move(opened);
  RunStep step;
  while (response.status() == v1::SESSION_STATUS_RUNNING) {
    if (response.look_again()) {
      // The session could not settle what it saw: another look at the same state, no action.
      ++step.look;
      step.noise.clear();
    } else {
      step = RunStep();
      step.step = response.step();
      step.action = convert::FromProto(response.next_action());
      SYM_ASSIGN_OR_RETURN(step.executed, robot.Execute(step.action, deadline));
      ++result.executed;
    }
    ++result.looks;
    SYM_ASSIGN_OR_RETURN(Observation seen, robot.Observe(deadline, &step.noise));
    v1::StepReport report;
    report.set_step(response.step());
    convert::ToProto(seen, report.mutable_observation());
    SYM_ASSIGN_OR_RETURN(response, session.Report(report));
    if (response.has_replan()) result.replan_seconds += response.replan().stats().search_seconds();
    step.seen = &seen;
    step.response = &response;
    if (on_step) SYM_RETURN_IF_ERROR(on_step(step));
  }
  result.status = response.status();
  result.reason = response.reason();
  result.replans = response.replans();
  result.goal_truly_holds = robot.GoalHolds();
  return result;
}

}  // namespace symbolizer::client
