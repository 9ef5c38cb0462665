#!/usr/bin/python3
"""Example Python client of the Symbolizer planner service.

Plans a PDDL task through a running symbolizer-planner and prints the result as JSON, like
`symbolizer plan --format json`. Uses stubs generated at build time by Debian's
python3-grpc-tools (<build>/client/python/gen); run it with /usr/bin/python3 (Debian's
python3-grpcio), e.g.

  /usr/bin/python3 client/python/plan_client.py --planner 127.0.0.1:50051 \
      --stubs build/client/python/gen \
      --domain ../shared/data/pddlgym/blocks.pddl \
      --problem ../shared/data/pddlgym/blocks/problem1.pddl

Exit code: 0 solved, 1 no plan, 2 bad input or error (message on stderr).
"""

import argparse
import json
import os
import sys


def read_task(domain_path, problem_path):
    """The PDDL domain and problem texts; OSError when one cannot be read."""
    with open(domain_path) as f:
        domain = f.read()
    with open(problem_path) as f:
        problem = f.read()
    return domain, problem


def open_channel(grpc, args):
    """Plaintext, or TLS (and a bearer token) as the --tls-* / --auth-token-file flags say."""
    if not args.tls_ca:
        if args.tls_cert or args.tls_key or args.auth_token_file:
            raise ValueError("--tls-cert, --tls-key and --auth-token-file need --tls-ca")
        return grpc.insecure_channel(args.planner)

    def read(path):
        with open(path, "rb") as f:
            return f.read()
    credentials = grpc.ssl_channel_credentials(
        root_certificates=read(args.tls_ca),
        private_key=read(args.tls_key) if args.tls_key else None,
        certificate_chain=read(args.tls_cert) if args.tls_cert else None)
    if args.auth_token_file:
        token = read(args.auth_token_file).decode("utf-8").strip()
        credentials = grpc.composite_channel_credentials(
            credentials, grpc.access_token_call_credentials(token))
    options = ([("grpc.ssl_target_name_override", args.tls_server_name)]
               if args.tls_server_name else [])
    return grpc.secure_channel(args.planner, credentials, options)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--planner", default="127.0.0.1:50051", help="planner HOST:PORT")
    parser.add_argument("--stubs", default=os.environ.get("SYMBOLIZER_PY_STUBS", ""),
                        help="folder of the generated *_pb2.py stubs")
    parser.add_argument("--domain", required=True, help="PDDL domain file")
    parser.add_argument("--problem", required=True, help="PDDL problem file")
    parser.add_argument("--world", default="pddl", help="world name")
    parser.add_argument("--engine", default="", help="search engine (default: the planner's)")
    parser.add_argument("--goal", default="", help="goal text (default: the problem's goal)")
    parser.add_argument("--max-expansions", type=int, default=0, help="expansion budget")
    parser.add_argument("--timeout", type=float, default=120, help="call deadline in seconds")
    parser.add_argument("--stream", action="store_true", help="use PlanStream, print progress")
    parser.add_argument("--health", action="store_true", help="check health before planning")
    parser.add_argument("--tls-ca", default="", help="PEM CA bundle of the planner: use TLS")
    parser.add_argument("--tls-cert", default="", help="PEM client certificate (mutual TLS)")
    parser.add_argument("--tls-key", default="", help="PEM key of --tls-cert")
    parser.add_argument("--tls-server-name", default="", help="name expected in the certificate")
    parser.add_argument("--auth-token-file", default="", help="bearer token file (needs TLS)")
    args = parser.parse_args()

    if args.stubs:
        sys.path.insert(0, args.stubs)
    try:
        import grpc
        from symbolizer.v1 import common_pb2, planner_pb2, planner_pb2_grpc
        from grpc_health.v1 import health_pb2, health_pb2_grpc
    except ImportError as e:
        print("plan_client: cannot import the stubs (%s); pass --stubs <build>/client/python/gen"
              % e, file=sys.stderr)
        return 2

    try:
        domain, problem = read_task(args.domain, args.problem)
    except OSError as e:
        print("plan_client: %s" % e, file=sys.stderr)
        return 2

    request = planner_pb2.PlanRequest(world=args.world, domain_pddl=domain, problem_pddl=problem,
                                      engine=args.engine)
    if args.goal:
        request.goal_text = args.goal
    request.budget.max_expansions = args.max_expansions

    try:
        channel = open_channel(grpc, args)
    except (OSError, ValueError) as e:
        print("plan_client: %s" % e, file=sys.stderr)
        return 2
    try:
        if args.health:
            health = health_pb2_grpc.HealthStub(channel)
            reply = health.Check(
                health_pb2.HealthCheckRequest(service="symbolizer.v1.PlannerService"),
                timeout=args.timeout)
            if reply.status != health_pb2.HealthCheckResponse.SERVING:
                print("plan_client: planner is not SERVING", file=sys.stderr)
                return 2
        stub = planner_pb2_grpc.PlannerServiceStub(channel)
        if args.stream:
            response = None
            for event in stub.PlanStream(request, timeout=args.timeout):
                if event.HasField("progress"):
                    p = event.progress
                    print("progress: expanded %d generated %d best goal count %d elapsed %.2fs"
                          % (p.expanded, p.generated, p.best_goal_count, p.elapsed_seconds),
                          file=sys.stderr)
                elif event.HasField("result"):
                    response = event.result
            if response is None:
                print("plan_client: stream ended without a result", file=sys.stderr)
                return 2
        else:
            response = stub.Plan(request, timeout=args.timeout)
    except grpc.RpcError as e:
        print("plan_client: %s: %s" % (e.code().name, e.details()), file=sys.stderr)
        return 2

    outcome = common_pb2.Outcome.Name(response.outcome)
    if outcome.startswith("OUTCOME_"):
        outcome = outcome[len("OUTCOME_"):]
    plan = ["(%s)" % " ".join([a.name] + list(a.args)) for a in response.plan.actions]
    stats = response.stats
    print(json.dumps({
        "outcome": outcome,
        "plan": plan,
        "validated": response.validated,
        "stats": {
            "expanded": stats.expanded,
            "generated": stats.generated,
            "successor_calls": stats.successor_calls,
            "search_seconds": stats.search_seconds,
        },
    }, indent=2))
    return 0 if outcome == "SOLVED" else 1


if __name__ == "__main__":
    sys.exit(main())
