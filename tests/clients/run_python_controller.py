#!/usr/bin/python3
"""ctest driver of the Python robot controller (client/python/robot_controller.py): starts the
three service binaries on loopback ports (live_services.py), checks that the planner alone
offers the ExecutionService and the proxied GroundingService (reflection), runs the controller
without a disturbance and with a slipped grasp, checks the JSON it prints (goal truly reached,
replans), and stops the servers with SIGTERM (expecting exit 0)."""

import json
import subprocess
import sys

from live_services import python_client_args, run_checks
from run_python_client import reflected_services


def main():
    args = python_client_args()

    return run_checks(args.bin_dir, lambda services: check(services, args),
                      "python robot controller")


def check(services, args):
    failures = []
    names = reflected_services(services.planner, args.stubs)
    for service in ("symbolizer.v1.ExecutionService", "symbolizer.v1.GroundingService"):
        if service not in names:
            failures.append("the planner does not offer %s: %s" % (service, names))
    base = ["/usr/bin/python3", args.client, "--planner", services.planner, "--sim",
            services.sim, "--stubs", args.stubs, "--domain", args.data + "/blocks.pddl",
            "--problem", args.data + "/blocks/problem1.pddl"]
    for extra, replans in (([], 0), (["--slip-step", "0"], 1)):
        run = subprocess.run(base + extra, capture_output=True, text=True, timeout=240)
        if run.returncode != 0:
            failures.append("%s: exit %d: %s" % (extra, run.returncode, run.stderr))
            continue
        result = json.loads(run.stdout)
        if (result["status"] != "SESSION_STATUS_GOAL_REACHED" or not result["goal_truly_holds"]
                or result["replans"] != replans or result["actions_executed"] <= 0):
            failures.append("%s: unexpected result %s" % (extra, run.stdout))
        if extra and "divergence:" not in run.stderr:
            failures.append("slip: no divergence printed: %s" % run.stderr)
    return failures


if __name__ == "__main__":
    sys.exit(main())
