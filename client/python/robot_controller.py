#!/usr/bin/python3
"""Example robot controller for the Symbolizer ExecutionService (closed-loop execution).

The controller opens one session on the planner (the only service a controller needs), then
loops: execute the action the server names, look at the scene, report what it saw, and follow
the (re)plan the server sends back, until the session ends. The "robot" here is a simulated one:
its true world is a task in a symbolizer-sim service (--sim), stepped by action name and rendered
as the observation. --slip-step N makes the robot's grasp slip at step N (the action has no
effect) to show a divergence and a replan. Prints one line per step on stderr and a JSON summary
on stdout. Run with /usr/bin/python3 (Debian's python3-grpcio) and the stubs generated at build
time, e.g.

  /usr/bin/python3 client/python/robot_controller.py --planner 127.0.0.1:50051 \\
      --sim 127.0.0.1:50052 --stubs build/client/python/gen \\
      --domain ../shared/data/pddlgym/blocks.pddl \\
      --problem ../shared/data/pddlgym/blocks/problem1.pddl --slip-step 0

Exit code: 0 the goal truly holds at the end, 1 it does not, 2 bad input or error.
"""

import argparse
import json
import os
import queue
import sys

from plan_client import read_task  # the example client beside this one

def atom_text(atom):
    return "(%s)" % " ".join([atom.predicate] + list(atom.args))


def goal_holds(info, state):
    """The task's goal literals on the packed state bits (bit i: byte i // 8, bit i % 8)."""
    def has(i):
        return i // 8 < len(state.bits) and (state.bits[i // 8] >> (i % 8)) & 1 == 1
    return all(has(g.atom) == g.positive for g in info.goal)


class Session:
    """One Execute stream: requests go through a queue, responses are read one by one."""

    def __init__(self, stub, timeout):
        self._requests = queue.Queue()
        self._responses = stub.Execute(iter(self._requests.get, None), timeout=timeout)

    def send(self, request):
        self._requests.put(request)
        return next(self._responses)

    def close(self):
        self._requests.put(None)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--planner", default="127.0.0.1:50051", help="planner HOST:PORT")
    parser.add_argument("--sim", default="127.0.0.1:50052",
                        help="simulator HOST:PORT holding the robot's true world")
    parser.add_argument("--stubs", default=os.environ.get("SYMBOLIZER_PY_STUBS", ""),
                        help="folder of the generated *_pb2.py stubs")
    parser.add_argument("--domain", required=True, help="PDDL domain file")
    parser.add_argument("--problem", required=True, help="PDDL problem file")
    parser.add_argument("--world", default="pddl", help="world name")
    parser.add_argument("--slip-step", type=int, default=-1, help="step whose action slips")
    parser.add_argument("--compare", choices=["all", "relevant"], default="relevant",
                        help="atoms the server compares with its prediction")
    parser.add_argument("--timeout", type=float, default=120, help="session deadline, seconds")
    args = parser.parse_args()

    if args.stubs:
        sys.path.insert(0, args.stubs)
    try:
        import grpc
        from symbolizer.v1 import common_pb2, execution_pb2, execution_pb2_grpc
        from symbolizer.v1 import simulator_pb2, simulator_pb2_grpc
    except ImportError as e:
        print("robot_controller: cannot import the stubs (%s); pass --stubs" % e, file=sys.stderr)
        return 2
    try:
        domain, problem = read_task(args.domain, args.problem)
    except OSError as e:
        print("robot_controller: %s" % e, file=sys.stderr)
        return 2

    spec = common_pb2.TaskSpec(world=args.world, domain_pddl=domain, problem_pddl=problem)
    start = execution_pb2.ExecuteRequest()
    start.start.plan.world = args.world
    start.start.plan.domain_pddl = domain
    start.start.plan.problem_pddl = problem
    start.start.monitor.compare = (execution_pb2.ATOM_SCOPE_ALL if args.compare == "all"
                                   else execution_pb2.ATOM_SCOPE_RELEVANT)
    running = execution_pb2.SESSION_STATUS_RUNNING
    session = None
    try:
        robot = simulator_pb2_grpc.SimulatorServiceStub(grpc.insecure_channel(args.sim))
        reset = robot.Reset(simulator_pb2.ResetRequest(spec=spec), timeout=args.timeout)
        state = reset.info.initial
        session = Session(execution_pb2_grpc.ExecutionServiceStub(
            grpc.insecure_channel(args.planner)), args.timeout)
        response = session.send(start)
        print("plan: %d actions" % len(response.plan.actions), file=sys.stderr)
        steps = 0
        while response.status == running:
            action = response.next_action
            if response.step != args.slip_step:
                stepped = robot.Step(simulator_pb2.StepRequest(spec=spec, state=state,
                                                               action=action),
                                     timeout=args.timeout)
                if stepped.applicable:
                    state = stepped.next
            steps += 1
            seen = robot.Render(simulator_pb2.RenderRequest(spec=spec, state=state),
                                timeout=args.timeout).observation
            report = execution_pb2.ExecuteRequest()
            report.report.step = response.step
            report.report.observation.CopyFrom(seen)
            step = response.step
            response = session.send(report)
            line = "step %d: %s" % (step, atom_text(common_pb2.Atom(predicate=action.name,
                                                                    args=action.args)))
            divergence = list(response.divergence.missing) + list(response.divergence.unexpected)
            if divergence:
                line += "  divergence: " + " ".join(atom_text(a) for a in divergence)
            if response.replanned:
                line += "  replanned: %d actions" % len(response.plan.actions)
            print(line, file=sys.stderr)
    except grpc.RpcError as e:
        print("robot_controller: %s: %s" % (e.code().name, e.details()), file=sys.stderr)
        return 2
    finally:
        if session is not None:
            session.close()

    truly = goal_holds(reset.info, state)
    print(json.dumps({
        "status": execution_pb2.SessionStatus.Name(response.status),
        "reason": response.reason,
        "actions_executed": steps,
        "replans": response.replans,
        "goal_truly_holds": truly,
    }, indent=2))
    return 0 if truly else 1


if __name__ == "__main__":
    sys.exit(main())
