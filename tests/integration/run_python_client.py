#!/usr/bin/python3
"""ctest driver: starts symbolizer-sim, symbolizer-grounder and symbolizer-planner on loopback
ports, lists each server's services through gRPC server reflection, runs
client/python/plan_client.py against the planner (unary with a health check, then streaming),
checks the JSON it prints, and stops the servers with SIGTERM (expecting exit 0)."""

import argparse
import json
import signal
import subprocess
import sys
import threading
import time


def start(binary, args):
    proc = subprocess.Popen([binary, "--listen", "127.0.0.1:0"] + args,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 30
    while time.time() < deadline:
        line = proc.stderr.readline()
        if not line:
            break
        if " listening on " in line:
            address = line.strip().split(" listening on ")[1]
            # Keep draining stderr so the server never blocks on a full pipe.
            threading.Thread(target=proc.stderr.read, daemon=True).start()
            return proc, address
    proc.kill()
    raise SystemExit("%s did not start" % binary)


def reflected_services(address, stubs):
    """The service names a server lists through reflection."""
    sys.path.insert(0, stubs)
    import grpc
    from grpc_reflection.v1alpha import reflection_pb2, reflection_pb2_grpc
    with grpc.insecure_channel(address) as channel:
        stub = reflection_pb2_grpc.ServerReflectionStub(channel)
        request = reflection_pb2.ServerReflectionRequest(list_services="")
        for response in stub.ServerReflectionInfo(iter([request]), timeout=30):
            return sorted(s.name for s in response.list_services_response.service)
    return []


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--stubs", required=True)
    parser.add_argument("--client", required=True)
    parser.add_argument("--data", required=True)
    args = parser.parse_args()

    procs = []
    failures = []
    try:
        sim, sim_addr = start(args.bin_dir + "/symbolizer-sim", [])
        procs.append(sim)
        grounder, grounder_addr = start(args.bin_dir + "/symbolizer-grounder", [])
        procs.append(grounder)
        planner, planner_addr = start(args.bin_dir + "/symbolizer-planner",
                                      ["--grounder", grounder_addr, "--sim", sim_addr])
        procs.append(planner)
        for address, service in ((sim_addr, "symbolizer.v1.SimulatorService"),
                                 (grounder_addr, "symbolizer.v1.GroundingService"),
                                 (planner_addr, "symbolizer.v1.PlannerService")):
            names = reflected_services(address, args.stubs)
            if service not in names or "grpc.health.v1.Health" not in names:
                failures.append("reflection on %s lists %s" % (address, names))
        base = ["/usr/bin/python3", args.client, "--planner", planner_addr, "--stubs", args.stubs,
                "--domain", args.data + "/blocks.pddl"]
        for extra, problem in (["--health"], "problem1.pddl"), (["--stream"], "problem3.pddl"):
            run = subprocess.run(base + ["--problem", args.data + "/blocks/" + problem] + extra,
                                 capture_output=True, text=True, timeout=240)
            if run.returncode != 0:
                failures.append("%s %s: exit %d: %s" % (problem, extra, run.returncode, run.stderr))
                continue
            result = json.loads(run.stdout)
            if result["outcome"] != "SOLVED" or not result["validated"] or not result["plan"]:
                failures.append("%s: unexpected result %s" % (problem, run.stdout))
            if not all(step.startswith("(") and step.endswith(")") for step in result["plan"]):
                failures.append("%s: malformed plan %s" % (problem, result["plan"]))
            if result["stats"]["expanded"] <= 0:
                failures.append("%s: no expansions reported" % problem)
        # A bad request exits 2 with the gRPC code on stderr.
        run = subprocess.run(base + ["--problem", args.data + "/blocks/problem1.pddl", "--world",
                                     "no-such-world"], capture_output=True, text=True, timeout=60)
        if run.returncode != 2 or "INVALID_ARGUMENT" not in run.stderr:
            failures.append("unknown world: exit %d, stderr %s" % (run.returncode, run.stderr))
    finally:
        for proc in reversed(procs):
            proc.send_signal(signal.SIGTERM)
            try:
                code = proc.wait(timeout=20)
                if code != 0:
                    failures.append("%s exited %d after SIGTERM" % (proc.args[0], code))
            except subprocess.TimeoutExpired:
                proc.kill()
                failures.append("%s ignored SIGTERM" % proc.args[0])
    for f in failures:
        print("FAIL:", f, file=sys.stderr)
    print("python client: %d failure(s)" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
