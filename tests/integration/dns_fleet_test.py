#!/usr/bin/env python3
"""Balancing that follows the fleet, through the real binaries: a planner reaches its simulators
by one name (`simfleet:PORT`) that a private hosts file resolves, in a mount namespace of this
test. Plans run while the set of addresses behind the name changes: a replica added to the name
serves at least a quarter of the Expand calls of the 10 s after it appears, without any
connection being recycled (the planner looks the name up again every 2 s; the servers' connection
age is 5 minutes), and half of them for a task it has not seen; a replica removed from the name
and killed costs no plan.

Needs root (unshare --mount, mount --bind); exits 77 (skipped) without it."""

import argparse
import os
import re
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "clients"))
import live_services  # noqa: E402

SKIP = 77


def free_port(host):
    with socket.socket() as s:
        s.bind((host, 0))
        return s.getsockname()[1]


def expand_calls(metrics_address):
    """Expand RPCs the simulator at metrics_address has answered OK (0 when unreachable)."""
    try:
        text = urllib.request.urlopen("http://%s/metrics" % metrics_address, timeout=5).read()
    except OSError:
        return 0
    total = 0.0
    for line in text.decode().splitlines():
        if line.startswith("grpc_server_call_duration_seconds_count{") \
                and 'grpc_method="symbolizer.v1.SimulatorService/Expand"' in line \
                and 'grpc_status="OK"' in line:
            total += float(line.rsplit(" ", 1)[1])
    return total


def write_hosts(path, addresses):
    # In place: the bind mount follows the inode, a rename would not be seen.
    with open(path, "w") as f:
        f.write("127.0.0.1 localhost\n")
        for a in addresses:
            f.write("%s simfleet\n" % a)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("--cli", required=True)
    parser.add_argument("--data", required=True)
    args = parser.parse_args()
    if os.geteuid() != 0:
        print("skipped: needs root for a private /etc/hosts")
        return SKIP
    probe = subprocess.run(["unshare", "--mount", "true"], capture_output=True)
    if probe.returncode != 0:
        print("skipped: unshare --mount is not allowed here: %s" % probe.stderr.decode().strip())
        return SKIP

    hosts = tempfile.NamedTemporaryFile("w", suffix=".hosts", delete=False).name
    write_hosts(hosts, ["127.0.0.2"])
    port = free_port("127.0.0.2")
    procs = []
    try:
        sims = {}
        for ip in ("127.0.0.2", "127.0.0.3"):
            metrics = "%s:%d" % (ip, free_port(ip))
            proc = subprocess.Popen(
                [args.bin_dir + "/symbolizer-sim", "--listen", "%s:%d" % (ip, port),
                 "--metrics_listen", metrics, "--max_connection_age_seconds", "300",
                 "--log_rpcs=false"], stderr=subprocess.DEVNULL)
            procs.append(proc)
            sims[ip] = (proc, metrics)
        grounder, grounder_address = live_services.start(args.bin_dir + "/symbolizer-grounder",
                                                         ["--log_rpcs=false"])
        procs.append(grounder)
        # The planner alone sees the private hosts file; native DNS resolution reads it.
        planner_cmd = ["unshare", "--mount", "--propagation", "private", "sh", "-c",
                       'mount --bind "$0" /etc/hosts && exec "$@"', hosts,
                       args.bin_dir + "/symbolizer-planner", "--listen", "127.0.0.1:0",
                       "--sim", "simfleet:%d" % port, "--grounder", grounder_address,
                       "--log_rpcs=false"]
        planner = subprocess.Popen(planner_cmd, stderr=subprocess.PIPE, text=True,
                                   env=dict(os.environ, GRPC_DNS_RESOLVER="native"))
        procs.append(planner)
        planner_address = None
        deadline = time.time() + 60
        while time.time() < deadline and planner_address is None:
            line = planner.stderr.readline()
            if not line:
                break
            if " listening on " in line:
                planner_address = line.strip().split(" listening on ")[1]
        if planner_address is None:
            print("FAIL: the planner did not start")
            return 1
        threading.Thread(target=planner.stderr.read, daemon=True).start()

        failures = []

        def plan(problem="problem5"):
            run = subprocess.run(
                [args.cli, "plan", "--planner", planner_address, "--quiet", "--format", "json",
                 "--domain", args.data + "/blocks.pddl",
                 "--problem", args.data + "/blocks/%s.pddl" % problem, "--deadline", "60"],
                capture_output=True, text=True)
            if run.returncode != 0:
                failures.append(run.stderr.strip())
            return run.returncode == 0

        a_metrics, b_metrics = sims["127.0.0.2"][1], sims["127.0.0.3"][1]
        for _ in range(3):
            plan()
        print("one name, one address: Expand calls A=%d B=%d"
              % (expand_calls(a_metrics), expand_calls(b_metrics)))
        if expand_calls(a_metrics) == 0 or expand_calls(b_metrics) != 0:
            print("FAIL: before the name grows, only replica A should serve")
            return 1

        # The fleet grows behind the name while plans run: the new replica's share of the next
        # 10 s.
        a0, b0 = expand_calls(a_metrics), expand_calls(b_metrics)
        write_hosts(hosts, ["127.0.0.2", "127.0.0.3"])
        grown = time.time()
        while time.time() - grown < 10:
            plan()
        a1, b1 = expand_calls(a_metrics) - a0, expand_calls(b_metrics) - b0
        print("name grows to two addresses: in the next 10 s Expand calls A=%d B=%d" % (a1, b1))
        if b1 < 0.25 * (a1 + b1):
            print("FAIL: the new replica served under a quarter of the calls of its first 10 s")
            return 1
        # From then on the two share the calls, also of a task neither has seen: the planner's
        # channel balances them round robin, and a server that asks for a task's spec gets it
        # with the channel's next calls (a resend alone goes round robin to the other server).
        a0, b0 = expand_calls(a_metrics), expand_calls(b_metrics)
        for _ in range(3):
            plan("problem7")
        a1, b1 = expand_calls(a_metrics) - a0, expand_calls(b_metrics) - b0
        print("then 3 plans of a new task: Expand calls A=%d B=%d" % (a1, b1))
        if b1 < 0.25 * (a1 + b1):
            print("FAIL: the new replica serves under a quarter of the calls")
            return 1

        # It shrinks: A leaves the name and dies; plans go on through B.
        write_hosts(hosts, ["127.0.0.3"])
        time.sleep(3)
        sims["127.0.0.2"][0].kill()
        before = expand_calls(b_metrics)
        ok = sum(plan() for _ in range(3))
        print("name shrinks to B, A killed: %d/3 plans solved, B Expand calls %d -> %d"
              % (ok, before, expand_calls(b_metrics)))
        if ok != 3 or expand_calls(b_metrics) <= before:
            print("FAIL: plans after the fleet shrank: %s" % failures[-3:])
            return 1
        if failures:
            print("FAIL: %d plans failed: %s" % (len(failures), failures[:3]))
            return 1
        print("1 passed, 0 failed")
        return 0
    finally:
        for proc in reversed(procs):
            if proc.poll() is None:
                proc.kill()
            proc.wait()
        os.unlink(hosts)


if __name__ == "__main__":
    sys.exit(main())
