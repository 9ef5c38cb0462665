#!/usr/bin/python3
"""ctest driver of the Node.js client: installs its npm dependencies with `npm ci` into the build
folder (from client/node/package-lock.json), starts symbolizer-sim, symbolizer-grounder and
symbolizer-planner on loopback ephemeral ports, waits for the planner's gRPC health, runs
client/node/plan_client.js (unary with a health check, then streaming, then a bad request) and
client/node/execute_client.js (a closed-loop session with a slipped grasp),
checks what it prints, and stops the servers with SIGTERM (expecting exit 0).

Skips (ctest SKIP_RETURN_CODE 77) only when node or npm is not installed."""

import argparse
import json
import os
import shutil
import subprocess
import sys

from live_services import LiveServices, wait_for

SKIP = 77


def install(source_dir, work_dir, npm):
    """Copies the client and its lock file to work_dir and runs `npm ci` there."""
    os.makedirs(work_dir, exist_ok=True)
    for name in ("package.json", "package-lock.json", "plan_client.js", "execute_client.js"):
        shutil.copy(os.path.join(source_dir, name), os.path.join(work_dir, name))
    run = subprocess.run([npm, "ci", "--no-audit", "--no-fund"], cwd=work_dir,
                         capture_output=True, text=True, timeout=600)
    if run.returncode != 0:
        raise RuntimeError("npm ci failed (exit %d):\n%s%s" % (run.returncode, run.stdout,
                                                              run.stderr))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True, help="folder of the three service binaries")
    parser.add_argument("--client-dir", required=True, help="client/node in the source tree")
    parser.add_argument("--proto-dir", required=True, help="proto/ in the source tree")
    parser.add_argument("--work-dir", required=True, help="where to npm ci (build folder)")
    parser.add_argument("--data", required=True, help="PDDLGym data folder")
    args = parser.parse_args()

    node = shutil.which("node")
    npm = shutil.which("npm")
    if not node or not npm:
        print("SKIP: node and npm are needed for the Node.js client test (not found on PATH)")
        return SKIP

    failures = []
    try:
        install(args.client_dir, args.work_dir, npm)
    except (RuntimeError, OSError, subprocess.TimeoutExpired) as e:
        print("FAIL: %s" % e, file=sys.stderr)
        return 1
    client = [node, os.path.join(args.work_dir, "plan_client.js"), "--proto-dir", args.proto_dir]

    services = LiveServices(args.bin_dir)
    try:
        with services:
            failures += check(client, services.planner, args.data)
            failures += check_execute([node, os.path.join(args.work_dir, "execute_client.js"),
                                       "--proto-dir", args.proto_dir], services, args.data)
    except (RuntimeError, OSError, ValueError, KeyError, subprocess.TimeoutExpired) as e:
        failures.append(str(e))
    failures += services.failures
    for f in failures:
        print("FAIL:", f, file=sys.stderr)
    print("node client: %d failure(s)" % len(failures))
    return 1 if failures else 0


def check_execute(client, services, data):
    """One closed-loop session with a slipped first grasp (execute_client.js); the failures."""
    run = subprocess.run(client + ["--planner", services.planner, "--sim", services.sim,
                                   "--domain", data + "/blocks.pddl",
                                   "--problem", data + "/blocks/problem1.pddl",
                                   "--slip-step", "0"],
                         capture_output=True, text=True, timeout=240)
    if run.returncode != 0:
        return ["execute: exit %d: %s" % (run.returncode, run.stderr)]
    result = json.loads(run.stdout)
    if (result["status"] != "SESSION_STATUS_GOAL_REACHED" or not result["goal_truly_holds"]
            or result["replans"] != 1 or "divergence:" not in run.stderr):
        return ["execute: unexpected result %s %s" % (run.stdout, run.stderr)]
    return []


def check(client, planner_addr, data):
    """Runs the client against the planner; returns the failures."""
    failures = []
    base = client + ["--planner", planner_addr, "--domain", data + "/blocks.pddl",
                     "--problem", data + "/blocks/problem1.pddl"]

    # Wait for health through the client itself: --health with an empty budget exits 0/1
    # once the planner is SERVING (1: no plan within 1 expansion), 2 while it is not.
    probe = []

    def healthy():
        probe[:] = [subprocess.run(base + ["--health", "--max-expansions", "1", "--timeout", "5"],
                                   capture_output=True, text=True, timeout=60)]
        return probe[0].returncode in (0, 1)

    if not wait_for(healthy):
        failures.append("planner never became healthy: %s" % probe[0].stderr)

    for extra in (["--health"], ["--stream"]):
        run = subprocess.run(base + extra, capture_output=True, text=True, timeout=240)
        if run.returncode != 0:
            failures.append("%s: exit %d: %s" % (extra, run.returncode, run.stderr))
            continue
        result = json.loads(run.stdout)
        if result["outcome"] != "SOLVED" or not result["validated"]:
            failures.append("%s: unexpected result %s" % (extra, run.stdout))
        if len(result["plan"]) != 6:
            failures.append("%s: expected the 6-step plan, got %s" % (extra, result["plan"]))
        if not all(s.startswith("(") and s.endswith(")") for s in result["plan"]):
            failures.append("%s: malformed plan %s" % (extra, result["plan"]))
        if result["stats"]["expanded"] <= 0:
            failures.append("%s: no expansions reported" % extra)
        if extra == ["--stream"] and "progress: expanded" not in run.stderr:
            # The planner sends at least one progress event before the result.
            failures.append("--stream: no progress printed: %s" % run.stderr)

    # A bad request exits 2 with the gRPC code on stderr, nothing on stdout.
    run = subprocess.run(base + ["--world", "no-such-world"], capture_output=True, text=True,
                         timeout=60)
    if run.returncode != 2 or "INVALID_ARGUMENT" not in run.stderr or run.stdout:
        failures.append("unknown world: exit %d, stderr %s" % (run.returncode, run.stderr))
    # No server at all: UNAVAILABLE, exit 2.
    run = subprocess.run(client + ["--planner", "127.0.0.1:1", "--timeout", "5", "--domain",
                                   data + "/blocks.pddl", "--problem",
                                   data + "/blocks/problem1.pddl"],
                         capture_output=True, text=True, timeout=60)
    if run.returncode != 2 or "UNAVAILABLE" not in run.stderr:
        failures.append("no server: exit %d, stderr %s" % (run.returncode, run.stderr))
    return failures


if __name__ == "__main__":
    sys.exit(main())
