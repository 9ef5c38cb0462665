#!/usr/bin/python3
"""ctest driver of the Python client: starts symbolizer-sim, symbolizer-grounder and
symbolizer-planner on loopback ports (live_services.py), lists each server's services through
gRPC server reflection, runs client/python/plan_client.py against the planner (unary with a
health check, then streaming, then a bad request), checks what it prints, and stops the servers
with SIGTERM (expecting exit 0)."""

import json
import subprocess
import sys

from live_services import python_client_args, run_checks


def reflected_services(address, stubs):
    """The service names a server lists through reflection, each with whether reflection also
    serves the file that defines it (what grpcurl-style tools need to call it)."""
    sys.path.insert(0, stubs)
    import grpc
    from grpc_reflection.v1alpha import reflection_pb2, reflection_pb2_grpc
    with grpc.insecure_channel(address) as channel:
        stub = reflection_pb2_grpc.ServerReflectionStub(channel)
        request = reflection_pb2.ServerReflectionRequest(list_services="")
        names = []
        for response in stub.ServerReflectionInfo(iter([request]), timeout=30):
            names = sorted(s.name for s in response.list_services_response.service)
            break
        described = {}
        for name in names:
            request = reflection_pb2.ServerReflectionRequest(file_containing_symbol=name)
            for response in stub.ServerReflectionInfo(iter([request]), timeout=30):
                described[name] = response.HasField("file_descriptor_response")
                break
        return described


def main():
    args = python_client_args()

    return run_checks(args.bin_dir, lambda services: check(services, args), "python client")


def check(services, args):
    """Reflection on every server, then the client against the planner; returns the failures."""
    failures = []
    for address, service in ((services.sim, "symbolizer.v1.SimulatorService"),
                             (services.grounder, "symbolizer.v1.GroundingService"),
                             (services.planner, "symbolizer.v1.PlannerService")):
        described = reflected_services(address, args.stubs)
        for name in (service, "grpc.health.v1.Health"):
            if not described.get(name):
                failures.append("reflection on %s does not describe %s: %s"
                                % (address, name, described))
    base = ["/usr/bin/python3", args.client, "--planner", services.planner, "--stubs", args.stubs,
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
        if extra == ["--stream"] and "progress: expanded" not in run.stderr:
            # The planner streams at least the search's final progress before the result.
            failures.append("--stream: no progress printed: %s" % run.stderr)
    # A bad request exits 2 with the gRPC code on stderr.
    run = subprocess.run(base + ["--problem", args.data + "/blocks/problem1.pddl", "--world",
                                 "no-such-world"], capture_output=True, text=True, timeout=60)
    if run.returncode != 2 or "INVALID_ARGUMENT" not in run.stderr:
        failures.append("unknown world: exit %d, stderr %s" % (run.returncode, run.stderr))
    return failures

if __name__ == "__main__":
    sys.exit(main())
