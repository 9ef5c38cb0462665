"""The three Symbolizer service binaries on loopback ephemeral ports, for the client tests
(run_node_client.py, run_python_client.py): start them, wait for a caller-given readiness
probe, and stop them with SIGTERM, expecting exit 0."""

import argparse
import signal
import sys
import subprocess
import threading
import time


def start(binary, args, timeout=60):
    """Starts a server on 127.0.0.1:0; returns (process, address) once it prints its address."""
    proc = subprocess.Popen([binary, "--listen", "127.0.0.1:0"] + args,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.time() + timeout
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
    proc.wait()
    raise RuntimeError("%s did not start" % binary)


def wait_for(probe, timeout=60):
    """Calls probe() every half second until it returns True or `timeout` seconds pass;
    returns whether it did."""
    deadline = time.time() + timeout
    while not probe():
        if time.time() > deadline:
            return False
        time.sleep(0.5)
    return True


class LiveServices:
    """symbolizer-sim, symbolizer-grounder and symbolizer-planner (planner -> both) from
    bin_dir. Use as a context manager; `failures` collects servers that did not stop cleanly."""

    def __init__(self, bin_dir):
        self.bin_dir = bin_dir
        self.procs = []
        self.failures = []
        self.sim = self.grounder = self.planner = None

    def __enter__(self):
        try:
            self.sim = self._start("symbolizer-sim", [])
            self.grounder = self._start("symbolizer-grounder", [])
            self.planner = self._start("symbolizer-planner",
                                       ["--grounder", self.grounder, "--sim", self.sim])
        except BaseException:
            self.stop()
            raise
        return self

    def __exit__(self, *exc):
        self.stop()
        return False

    def _start(self, name, args):
        proc, address = start(self.bin_dir + "/" + name, args)
        self.procs.append(proc)
        return address

    def stop(self):
        """SIGTERM in reverse start order; a server that exits non-zero or hangs is a failure."""
        for proc in reversed(self.procs):
            proc.send_signal(signal.SIGTERM)
            try:
                code = proc.wait(timeout=20)
                if code != 0:
                    self.failures.append("%s exited %d after SIGTERM" % (proc.args[0], code))
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
                self.failures.append("%s ignored SIGTERM" % proc.args[0])
        self.procs = []


def run_checks(bin_dir, check, label):
    """Runs check(services) -> failures with the three services up, prints the failures (and
    those of a server that did not stop cleanly) and returns the exit code."""
    failures = []
    services = LiveServices(bin_dir)
    try:
        with services:
            failures += check(services)
    except (RuntimeError, OSError, ValueError, KeyError, subprocess.TimeoutExpired) as e:
        failures.append(str(e))
    failures += services.failures
    for f in failures:
        print("FAIL:", f, file=sys.stderr)
    print("%s: %d failure(s)" % (label, len(failures)))
    return 1 if failures else 0


def python_client_args():
    """The flags of the Python client drivers (run_python_client.py, run_python_controller.py)."""
    parser = argparse.ArgumentParser()
    for flag in ("--bin-dir", "--stubs", "--client", "--data"):
        parser.add_argument(flag, required=True)
    return parser.parse_args()
