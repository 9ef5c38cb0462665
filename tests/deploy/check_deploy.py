#!/usr/bin/python3
"""Deployment check, run as a ctest (no Docker engine or cluster needed).

Parses deploy/compose/docker-compose.yml, deploy/k8s/*.yaml and the Dockerfile, and checks them
against the real binaries:
  - every command names one of the service binaries, and every --flag in it is a flag that
    binary really has (from `BINARY --helpfull`), with a value where the flag takes one;
  - listen ports, published/exposed/container ports, Service ports, health checks and probes
    agree; the planner's --grounder / --sim addresses name a service and its port;
  - the health service names the probes ask for are the ones the live binaries report SERVING
    (each binary is started on a loopback port and probed with deploy/health/symbolizer-health,
    then stopped with SIGTERM, which must exit 0);
  - Kubernetes: Deployments with resource requests, gRPC readiness and liveness probes, non-root
    security contexts; Services whose selectors and target ports resolve; a headless Service
    for the simulator replicas; a CPU autoscaler on an existing Deployment;
  - every service serves Prometheus metrics (--metrics_listen on a port of its own): exposed in
    compose; in Kubernetes a containerPort named metrics and matching prometheus.io annotations;
    live, each binary's /metrics answers with the RPC series after the health probes;
  - live TLS: a simulator with --tls_cert/--tls_key/--auth_token_file is SERVING to
    symbolizer-health over TLS (health checks need no token) and not to a plaintext probe;
  - the Dockerfile is multi-stage Debian 12, installs through scripts/install-deps.sh, ships
    the binaries and the health tool, and runs as a non-root user;
  - scale-out (issue #15): compose builds one image once, keeps to keys Compose v1.29 accepts,
    reaches the simulators by a dns:/// name of a scalable service, publishes plaintext ports
    on 127.0.0.1 only; Kubernetes sets no replicas under the HPA and has PodDisruptionBudgets,
    topology spread, RuntimeDefault seccomp, appProtocol grpc, and NetworkPolicies that let only
    the planner reach the simulator and the grounder.

  check_deploy.py --root SRC --bin-dir DIR [--cli PATH] [--self-check]

--self-check mutates the parsed files (a bogus flag, a wrong probe port, a missing headless
Service, ...) and fails unless every mutation is caught.
"""

import argparse
import copy
import glob
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

import yaml

BINARIES = ("symbolizer-planner", "symbolizer-grounder", "symbolizer-sim")
HEALTH_TOOL = "symbolizer-health"
HEALTH_TOOL_FLAGS = {f: False for f in ("addr", "service", "timeout", "tls_ca", "tls_cert",
                                        "tls_key", "tls_server_name")}
FLAG_LINE = re.compile(r"^\s+--([A-Za-z0-9_]+) \((.*?)\); default: (.*?);?$", re.MULTILINE)


# ---------------------------------------------------------------------------------------------
# Facts about the binaries.

def binary_flags(path):
    """{flag name: is_bool} from `path --helpfull` (absl prints every flag with its default)."""
    out = subprocess.run([path, "--helpfull"], capture_output=True, text=True, timeout=60)
    text = out.stdout + out.stderr
    # absl wraps long help lines; join continuation lines so each flag sits on one line.
    joined = re.sub(r"\n\s{6,}(?!--)", " ", text)
    flags = {}
    for name, _, default in FLAG_LINE.findall(joined):
        flags[name] = default.strip() in ("true", "false")
    for name in re.findall(r"^\s+--([A-Za-z0-9_]+) \(", text, re.MULTILINE):
        flags.setdefault(name, False)
    if "listen" not in flags:
        raise RuntimeError(f"{path} --helpfull lists no --listen flag:\n{text[:2000]}")
    return flags


def parse_command(argv, flags, where, errors):
    """{flag: [values]} of argv[1:], checked against `flags`; errors appended."""
    values = {}
    i = 1
    while i < len(argv):
        tok = str(argv[i])
        if not tok.startswith("--"):
            errors.append(f"{where}: stray argument {tok!r}")
            i += 1
            continue
        name, eq, value = tok[2:].partition("=")
        if name not in flags:
            errors.append(f"{where}: {argv[0]} has no flag --{name}")
            i += 1
            continue
        if not eq:
            if flags[name]:
                value = "true"
            elif i + 1 < len(argv) and not str(argv[i + 1]).startswith("--"):
                i += 1
                value = str(argv[i])
            else:
                errors.append(f"{where}: --{name} needs a value")
        values.setdefault(name, []).append(value)
        i += 1
    return values


def port_of(address):
    """The port of HOST:PORT or dns:///HOST:PORT, or None."""
    m = re.match(r"^(?:dns:///)?([^:/]+):(\d+)$", address or "")
    return (m.group(1), int(m.group(2))) if m else (None, None)


# ---------------------------------------------------------------------------------------------
# Compose.

# Top-level keys both Compose v1.29 (Debian's) and v2 accept; v1 rejects `name:`.
COMPOSE_TOP_LEVEL = {"version", "services", "networks", "volumes", "secrets", "configs"}


def replicas_of(svc):
    """How many containers `up` starts for a compose service by default."""
    return int(svc.get("scale", (svc.get("deploy") or {}).get("replicas", 1)))


def host_ip_of(published):
    """The host address of a `ports:` entry ("127.0.0.1:50051:50051" -> 127.0.0.1), or None
    when it binds every interface."""
    if isinstance(published, dict):
        return published.get("host_ip")
    parts = str(published).rsplit(":", 2)
    return parts[0] if len(parts) == 3 else None


def check_compose(compose, flags, health_names, errors):
    for key in compose:
        if key not in COMPOSE_TOP_LEVEL and not key.startswith("x-"):
            errors.append(f"compose: top-level {key!r} breaks Compose v1.29 (Debian's)")
    services = compose.get("services") or {}
    builders = [n for n, s in services.items() if s.get("build")]
    if len(builders) != 1:
        errors.append(f"compose: the image must be built once, by one service, not by {builders}")
    images = {s.get("image") for s in services.values()}
    if len(images) != 1 or None in images:
        errors.append(f"compose: every service must run the one image, not "
                      f"{sorted(map(str, images))}")
    listen = {}   # service -> (binary, port)
    for name, svc in services.items():
        where = f"compose service {name}"
        cmd = svc.get("command")
        if not isinstance(cmd, list) or not cmd:
            errors.append(f"{where}: command must be a list")
            continue
        binary = cmd[0]
        if binary not in flags:
            errors.append(f"{where}: command runs {binary!r}, not one of {BINARIES}")
            continue
        values = parse_command(cmd, flags[binary], where, errors)
        host, port = port_of((values.get("listen") or [""])[0])
        if port is None:
            errors.append(f"{where}: no --listen HOST:PORT")
            continue
        if host not in ("0.0.0.0", "[::]"):
            errors.append(f"{where}: listens on {host}, unreachable from other containers")
        listen[name] = (binary, port, values)
        if not svc.get("image") and not svc.get("build"):
            errors.append(f"{where}: no image or build")
        user = str(svc.get("user", ""))
        if user.split(":")[0] in ("", "0", "root"):
            errors.append(f"{where}: must run as a non-root user")
        exposed = {int(str(p).split(":")[-1].split("/")[0]) for p in svc.get("expose", [])}
        published = {int(str(p).split(":")[-1].split("/")[0]) for p in svc.get("ports", [])}
        # Plaintext gRPC only on the host's loopback; with TLS any interface may be published.
        if "tls_cert" not in values:
            for p in svc.get("ports", []):
                if host_ip_of(p) not in ("127.0.0.1", "::1", "[::1]"):
                    errors.append(f"{where}: publishes {p} beyond 127.0.0.1 without TLS")
        if binary == "symbolizer-sim":
            # `--scale sim=N` needs replicas that differ only by their container.
            if svc.get("container_name") or svc.get("ports"):
                errors.append(f"{where}: container_name or host ports keep it from scaling")
        if port not in exposed | published:
            errors.append(f"{where}: listen port {port} is neither exposed nor published")
        mhost, mport = port_of((values.get("metrics_listen") or [""])[0])
        if mport is None:
            errors.append(f"{where}: no --metrics_listen HOST:PORT")
        else:
            if mhost not in ("0.0.0.0", "[::]"):
                errors.append(f"{where}: metrics on {mhost}, unreachable for a scraper")
            if mport == port:
                errors.append(f"{where}: metrics port {mport} is the gRPC port")
            if mport not in exposed | published:
                errors.append(f"{where}: metrics port {mport} is neither exposed nor published")
        hc = (svc.get("healthcheck") or {}).get("test")
        if not isinstance(hc, list) or hc[:2] != ["CMD", HEALTH_TOOL]:
            errors.append(f"{where}: healthcheck must run [CMD, {HEALTH_TOOL}, ...]")
        else:
            args = parse_command(hc[1:], HEALTH_TOOL_FLAGS, f"{where} healthcheck", errors)
            _, hport = port_of((args.get("addr") or [""])[0])
            if hport != port:
                errors.append(f"{where}: healthcheck probes port {hport}, service listens on {port}")
            service = (args.get("service") or [""])[0]
            if service not in ("", health_names[binary]):
                errors.append(f"{where}: healthcheck asks for {service!r}; {binary} serves "
                              f"{health_names[binary]!r}")

    by_binary = {}
    for name, (binary, _, _) in listen.items():
        by_binary.setdefault(binary, []).append(name)
    if sum(replicas_of(services[n]) for n in by_binary.get("symbolizer-sim", [])) < 2:
        errors.append("compose: needs two or more simulator replicas (scale: 2)")
    for b in ("symbolizer-planner", "symbolizer-grounder"):
        if len(by_binary.get(b, [])) != 1:
            errors.append(f"compose: needs exactly one {b} service")
    for name, (binary, port, values) in listen.items():
        if binary != "symbolizer-planner":
            continue
        where = f"compose service {name}"
        targets = [("grounder", v) for v in values.get("grounder", [])]
        targets += [("sim", v) for v in values.get("sim", [])]
        sims = set()
        for flag, addr in targets:
            host, tport = port_of(addr)
            want = "symbolizer-grounder" if flag == "grounder" else "symbolizer-sim"
            if host not in listen or listen[host][0] != want:
                errors.append(f"{where}: --{flag} {addr} names no {want} service")
                continue
            if listen[host][1] != tport:
                errors.append(f"{where}: --{flag} {addr}: {host} listens on {listen[host][1]}")
            if flag == "sim":
                sims.add(host)
                # A plain HOST:PORT gets pick_first: one replica of a scaled service.
                if not addr.startswith("dns:///"):
                    errors.append(f"{where}: --sim {addr} reaches one replica; dns:///{addr} "
                                  f"spreads over all of them (round_robin)")
            cond = ((services[name].get("depends_on") or {}).get(host) or {}).get("condition")
            if cond != "service_healthy":
                errors.append(f"{where}: must depend on {host} being service_healthy")
        if not values.get("grounder"):
            errors.append(f"{where}: no --grounder")
        if sum(replicas_of(services[h]) for h in sims) < 2:
            errors.append(f"{where}: --sim must reach at least two simulator replicas")
        published = [str(p) for p in services[name].get("ports", [])]
        if not any(p.split(":")[-1] == str(port) for p in published):
            errors.append(f"{where}: the planner's port {port} is not published")
    return listen


# ---------------------------------------------------------------------------------------------
# Kubernetes.

def check_k8s(docs, flags, health_names, errors):
    deployments = {d["metadata"]["name"]: d for d in docs if d.get("kind") == "Deployment"}
    services = {d["metadata"]["name"]: d for d in docs if d.get("kind") == "Service"}
    hpas = [d for d in docs if d.get("kind") == "HorizontalPodAutoscaler"]
    pdbs = [d for d in docs if d.get("kind") == "PodDisruptionBudget"]
    policies = [d for d in docs if d.get("kind") == "NetworkPolicy"]
    info = {}  # deployment -> (binary, port, values, pod labels)
    for name, dep in deployments.items():
        where = f"k8s Deployment {name}"
        spec = dep.get("spec") or {}
        tmpl = spec.get("template") or {}
        labels = (tmpl.get("metadata") or {}).get("labels") or {}
        selector = (spec.get("selector") or {}).get("matchLabels") or {}
        if not selector or any(labels.get(k) != v for k, v in selector.items()):
            errors.append(f"{where}: selector does not match the pod labels")
        pod = tmpl.get("spec") or {}
        psc = pod.get("securityContext") or {}
        if not psc.get("runAsNonRoot") or psc.get("runAsUser", 0) == 0:
            errors.append(f"{where}: pod must run as non-root (runAsNonRoot, runAsUser != 0)")
        if (psc.get("seccompProfile") or {}).get("type") != "RuntimeDefault":
            errors.append(f"{where}: pod needs seccompProfile RuntimeDefault")
        if not any(c.get("topologyKey") == "kubernetes.io/hostname"
                   and matches((c.get("labelSelector") or {}).get("matchLabels"), labels)
                   for c in pod.get("topologySpreadConstraints") or []):
            errors.append(f"{where}: needs a topology spread over kubernetes.io/hostname "
                          f"selecting its own pods")
        containers = pod.get("containers") or []
        if len(containers) != 1:
            errors.append(f"{where}: expected one container")
            continue
        c = containers[0]
        argv = list(c.get("command") or []) + list(c.get("args") or [])
        if not argv or argv[0] not in flags:
            errors.append(f"{where}: runs {argv[:1]}, not one of {BINARIES}")
            continue
        binary = argv[0]
        values = parse_command(argv, flags[binary], where, errors)
        _, port = port_of((values.get("listen") or [""])[0])
        ports = {p.get("name"): p.get("containerPort") for p in c.get("ports") or []}
        if port is None or ports.get("grpc") != port:
            errors.append(f"{where}: --listen port {port} is not the containerPort named grpc "
                          f"({ports.get('grpc')})")
        _, mport = port_of((values.get("metrics_listen") or [""])[0])
        annotations = (tmpl.get("metadata") or {}).get("annotations") or {}
        if mport is None:
            errors.append(f"{where}: no --metrics_listen HOST:PORT")
        elif ports.get("metrics") != mport:
            errors.append(f"{where}: --metrics_listen port {mport} is not the containerPort named "
                          f"metrics ({ports.get('metrics')})")
        elif (str(annotations.get("prometheus.io/scrape")) != "true"
              or str(annotations.get("prometheus.io/port")) != str(mport)
              or annotations.get("prometheus.io/path", "/metrics") != "/metrics"):
            errors.append(f"{where}: prometheus.io annotations {annotations} do not scrape "
                          f"/metrics on port {mport}")
        for probe_name in ("readinessProbe", "livenessProbe"):
            probe = (c.get(probe_name) or {}).get("grpc")
            if not probe:
                errors.append(f"{where}: {probe_name} must be a gRPC probe")
                continue
            if probe.get("port") != port:
                errors.append(f"{where}: {probe_name} probes port {probe.get('port')}, "
                              f"the server listens on {port}")
            service = probe.get("service", "")
            if service not in ("", health_names[binary]):
                errors.append(f"{where}: {probe_name} asks for {service!r}; {binary} serves "
                              f"{health_names[binary]!r}")
        requests = (c.get("resources") or {}).get("requests") or {}
        if "cpu" not in requests or "memory" not in requests:
            errors.append(f"{where}: needs cpu and memory resource requests")
        info[name] = (binary, port, values, labels)

    def selected(svc):
        return [d for d, (_, _, _, labels) in info.items()
                if matches((svc.get("spec") or {}).get("selector"), labels)]

    svc_port = {}  # service name -> (binary, port, headless)
    for name, svc in services.items():
        where = f"k8s Service {name}"
        targets = selected(svc)
        if len(targets) != 1:
            errors.append(f"{where}: selects {len(targets)} Deployments, expected 1")
            continue
        binary, port, _, _ = info[targets[0]]
        for p in (svc.get("spec") or {}).get("ports") or []:
            tp = p.get("targetPort", p.get("port"))
            if tp not in ("grpc", port):
                errors.append(f"{where}: targetPort {tp} is not the server's gRPC port {port}")
            if p.get("appProtocol") != "grpc":
                errors.append(f"{where}: port {p.get('port')} needs appProtocol: grpc")
            svc_port[name] = (binary, p.get("port"),
                              (svc.get("spec") or {}).get("clusterIP") == "None")
    if not any(b == "symbolizer-sim" and headless for b, _, headless in svc_port.values()):
        errors.append("k8s: needs a headless Service (clusterIP: None) for the simulator replicas")

    for name, (binary, _, values, _) in info.items():
        if binary != "symbolizer-planner":
            continue
        where = f"k8s Deployment {name}"
        for flag, want in (("grounder", "symbolizer-grounder"), ("sim", "symbolizer-sim")):
            addrs = values.get(flag) or []
            if not addrs:
                errors.append(f"{where}: no --{flag}")
            for addr in addrs:
                host, port = port_of(addr)
                host = (host or "").split(".")[0]
                if host not in svc_port or svc_port[host][0] != want:
                    errors.append(f"{where}: --{flag} {addr} names no Service of {want}")
                elif svc_port[host][1] != port:
                    errors.append(f"{where}: --{flag} {addr}: Service {host} has port "
                                  f"{svc_port[host][1]}")
                elif flag == "sim" and not svc_port[host][2]:
                    errors.append(f"{where}: --sim {addr} should use the headless Service")

    if not hpas:
        errors.append("k8s: needs a HorizontalPodAutoscaler")
    for hpa in hpas:
        where = f"k8s HPA {hpa['metadata']['name']}"
        ref = (hpa.get("spec") or {}).get("scaleTargetRef") or {}
        if ref.get("kind") != "Deployment" or ref.get("name") not in info:
            errors.append(f"{where}: scales {ref}, not a Deployment here")
        metrics = (hpa.get("spec") or {}).get("metrics") or []
        if not any((m.get("resource") or {}).get("name") == "cpu" for m in metrics):
            errors.append(f"{where}: needs a CPU resource metric")
        if (hpa.get("spec") or {}).get("minReplicas", 1) < 2:
            errors.append(f"{where}: keep at least two replicas")
        if "replicas" in (deployments.get(ref.get("name")) or {}).get("spec", {}):
            errors.append(f"{where}: Deployment {ref.get('name')} sets replicas, which every "
                          f"kubectl apply resets under the HPA")
    check_disruption_budgets(deployments, info, hpas, pdbs, errors)
    check_network_policies(info, policies, errors)


def matches(selector, labels):
    """Whether matchLabels `selector` (non-empty) selects pods labelled `labels`."""
    selector = (selector or {}).get("matchLabels", selector) or {}
    return bool(selector) and all(labels.get(k) == v for k, v in selector.items())


def check_disruption_budgets(deployments, info, hpas, pdbs, errors):
    """Every Deployment has a PodDisruptionBudget that lets a drain proceed one pod at a time."""
    for name, (_, _, _, labels) in info.items():
        where = f"k8s Deployment {name}"
        mine = [p for p in pdbs if matches((p.get("spec") or {}).get("selector"), labels)]
        if len(mine) != 1:
            errors.append(f"{where}: needs one PodDisruptionBudget, has {len(mine)}")
            continue
        spec = mine[0].get("spec") or {}
        least = min([(h.get("spec") or {}).get("minReplicas", 1) for h in hpas
                     if (h.get("spec") or {}).get("scaleTargetRef", {}).get("name") == name]
                    or [(deployments[name].get("spec") or {}).get("replicas", 1)])
        if "maxUnavailable" in spec:
            if int(spec["maxUnavailable"]) < 1:
                errors.append(f"{where}: PodDisruptionBudget maxUnavailable 0 blocks every drain")
        elif int(spec.get("minAvailable", least)) >= least:
            errors.append(f"{where}: PodDisruptionBudget minAvailable "
                          f"{spec.get('minAvailable')} of {least} replicas blocks every drain")
        if least < 2:
            errors.append(f"{where}: one replica: every drain is an outage")


def check_network_policies(info, policies, errors):
    """Only the planner's pods may reach the simulator's and the grounder's gRPC ports."""
    def only_planner(peer):
        selector = peer.get("podSelector")
        return set(peer) == {"podSelector"} and all(
            matches(selector, labels) == (b == "symbolizer-planner")
            for b, _, _, labels in info.values())

    for name, (binary, port, _, labels) in info.items():
        if binary == "symbolizer-planner":
            continue
        where = f"k8s Deployment {name}"
        mine = [p for p in policies if matches((p.get("spec") or {}).get("podSelector"), labels)
                and "Ingress" in ((p.get("spec") or {}).get("policyTypes") or [])]
        if not mine:
            errors.append(f"{where}: no NetworkPolicy limits who reaches it")
            continue
        admitted = False
        for rule in (r for p in mine for r in (p.get("spec") or {}).get("ingress") or []):
            ports = rule.get("ports")
            if ports and not any(q.get("port") in ("grpc", port) for q in ports):
                continue
            peers = rule.get("from")
            if not peers or not all(only_planner(peer) for peer in peers):
                errors.append(f"{where}: NetworkPolicy lets {peers or 'everyone'} reach its "
                              f"gRPC port, not only the planner")
            admitted = True
        if not admitted:
            errors.append(f"{where}: NetworkPolicy does not let the planner reach port {port}")


def check_kustomization(k8s_dir, kustomization, errors):
    listed = set((kustomization or {}).get("resources") or [])
    files = {os.path.basename(p) for p in glob.glob(os.path.join(k8s_dir, "*.yaml"))}
    files.discard("kustomization.yaml")
    if listed != files:
        errors.append(f"k8s kustomization lists {sorted(listed)}, the folder has {sorted(files)}")


# ---------------------------------------------------------------------------------------------
# Dockerfile.

# Folders the image's build must copy: the layers of the services and the CLI, and every folder
# the root CMakeLists.txt includes files from (cmake/Embed.cmake, ...).
SERVICE_SOURCE_DIRS = ("core", "sim", "proto", "server", "client")


def source_dirs_built(cmake_text):
    included = re.findall(r"include\(\$\{PROJECT_SOURCE_DIR\}/([^/)]+)/", cmake_text)
    return sorted(set(SERVICE_SOURCE_DIRS) | set(included))


def check_dockerfile(text, cmake_text, errors):
    for folder in source_dirs_built(cmake_text):
        if not re.search(rf"^COPY\s+{re.escape(folder)}/?\s+/src/{re.escape(folder)}/?\s*$", text,
                         re.MULTILINE):
            errors.append(f"Dockerfile: the build stage does not copy {folder}/, which the "
                          "CMake build reads")
    stages = re.findall(r"^FROM\s+(\S+)(?:\s+AS\s+(\S+))?", text, re.MULTILINE | re.IGNORECASE)
    if len(stages) < 2:
        errors.append("Dockerfile: must be multi-stage")
    names = set()
    for image, name in stages:
        if not image.startswith("debian:bookworm") and image not in names:
            errors.append(f"Dockerfile: stage from {image}, not Debian 12 (bookworm)")
        names.add(name)
    # The compile layer must survive edits to docs, tests and deploy files.
    if re.search(r"^COPY\s+\.\s", text, re.MULTILINE):
        errors.append("Dockerfile: COPY . invalidates the build on any edit; copy the sources")
    if "scripts/install-deps.sh" not in text or "scripts/debian-packages.txt" not in text:
        errors.append("Dockerfile: must install through scripts/install-deps.sh and the package list")
    for b in BINARIES + ("client/symbolizer", HEALTH_TOOL):
        if b not in text:
            errors.append(f"Dockerfile: does not ship {b}")
    users = re.findall(r"^USER\s+(\S+)", text, re.MULTILINE)
    if not users or users[-1].split(":")[0] in ("0", "root"):
        errors.append("Dockerfile: the runtime stage must end with a non-root USER")
    if "--no-install-recommends" not in text:
        errors.append("Dockerfile: apt-get install without --no-install-recommends")


# ---------------------------------------------------------------------------------------------
# Live: start each binary, probe its health with the names the configs use, stop it.

def start(argv):
    """(process, gRPC port, metrics port or None) once the binary prints its address."""
    proc = subprocess.Popen(argv, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
    deadline = time.time() + 30
    line = ""
    metrics_port = None
    while time.time() < deadline:
        line = proc.stderr.readline()
        m = re.search(r"metrics on port (\d+)", line)
        if m:
            metrics_port = int(m.group(1))
        m = re.search(r"listening on (\S+):(\d+)", line)
        if m:
            # Keep draining stderr (one JSON line per RPC) so the server never blocks on it.
            threading.Thread(target=proc.stderr.read, daemon=True).start()
            return proc, int(m.group(2)), metrics_port
        if not line and proc.poll() is not None:
            break
    proc.kill()
    raise RuntimeError(f"{argv[0]} did not start: {line}")


def scrape(port):
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/metrics", timeout=10) as reply:
        return reply.read().decode("utf-8")


def stop(proc, name, errors):
    proc.send_signal(signal.SIGTERM)
    try:
        rc = proc.wait(timeout=30)
    except subprocess.TimeoutExpired:
        proc.kill()
        rc = "timeout"
    if rc != 0:
        errors.append(f"{name}: exit status {rc} after SIGTERM, expected 0")


def health(tool, port, service, extra=()):
    argv = [tool, "--addr", f"127.0.0.1:{port}", "--timeout", "10"] + list(extra)
    if service is not None:
        argv += ["--service", service]
    return subprocess.run(argv, capture_output=True, text=True, timeout=60).returncode


# A domain series each binary's /metrics must carry from the start.
DOMAIN_SERIES = {"symbolizer-sim": "symbolizer_sim_expanded_states_total",
                 "symbolizer-grounder": "symbolizer_grounder_vlm_calls_total",
                 "symbolizer-planner": "symbolizer_planner_expansions_total"}


def check_live(bin_dir, tool, health_names, errors):
    procs = []
    try:
        metrics = ["--metrics_listen", "127.0.0.1:0"]
        sim, sim_port, sim_metrics = start(
            [os.path.join(bin_dir, "symbolizer-sim"), "--listen", "127.0.0.1:0"] + metrics)
        procs.append(("symbolizer-sim", sim))
        grd, grd_port, grd_metrics = start([os.path.join(bin_dir, "symbolizer-grounder"),
                                            "--listen", "127.0.0.1:0", "--backend", "oracle"]
                                           + metrics)
        procs.append(("symbolizer-grounder", grd))
        pln, pln_port, pln_metrics = start(
            [os.path.join(bin_dir, "symbolizer-planner"), "--listen", "127.0.0.1:0",
             "--grounder", f"127.0.0.1:{grd_port}", "--sim", f"127.0.0.1:{sim_port}",
             "--sim", f"dns:///127.0.0.1:{sim_port}"] + metrics)
        procs.append(("symbolizer-planner", pln))
        for name, port, mport in (("symbolizer-sim", sim_port, sim_metrics),
                                  ("symbolizer-grounder", grd_port, grd_metrics),
                                  ("symbolizer-planner", pln_port, pln_metrics)):
            for service in (None, health_names[name]):
                if health(tool, port, service) != 0:
                    errors.append(f"{name}: health service does not report {service or 'the server'} SERVING")
            # The probe must be able to fail: an unknown service name is not SERVING.
            if health(tool, port, "symbolizer.v1.NoSuchService") == 0:
                errors.append(f"{name}: {HEALTH_TOOL} reports an unknown service as SERVING")
            if mport is None:
                errors.append(f"{name}: --metrics_listen given, no 'metrics on port' line")
                continue
            text = scrape(mport)
            checks = re.findall(r'^grpc_server_call_started_total\{'
                                r'[^}]*grpc_method="grpc.health.v1.Health/[^}]*\} (\S+)$',
                                text, re.MULTILINE)
            if not checks or sum(float(v) for v in checks) < 3:
                errors.append(f"{name}: /metrics does not count the health checks: {checks}")
            if not re.search(r"^" + DOMAIN_SERIES[name] + r" ", text, re.MULTILINE):
                errors.append(f"{name}: /metrics has no {DOMAIN_SERIES[name]}")
    finally:
        for name, proc in reversed(procs):
            stop(proc, name, errors)
    if health(tool, 1, None) == 0:
        errors.append(f"{HEALTH_TOOL}: reports SERVING for a closed port")


def check_live_tls(root, bin_dir, tool, health_names, errors):
    """A simulator behind TLS and a bearer token, probed the way a TLS deployment would be."""
    with tempfile.TemporaryDirectory() as tls:
        made = subprocess.run([os.path.join(root, "tests", "server", "make_test_certs.sh"), tls],
                              capture_output=True, text=True, timeout=120)
        if made.returncode != 0:
            errors.append(f"make_test_certs.sh failed: {made.stderr[:300]}")
            return
        sim_bin = os.path.join(bin_dir, "symbolizer-sim")
        secure = ["--tls_cert", f"{tls}/server.pem", "--tls_key", f"{tls}/server.key",
                  "--auth_token_file", f"{tls}/token.txt"]
        proc, port, _ = start([sim_bin, "--listen", "127.0.0.1:0"] + secure)
        try:
            name = health_names["symbolizer-sim"]
            if health(tool, port, name, ["--tls_ca", f"{tls}/ca.pem"]) != 0:
                errors.append("symbolizer-sim with TLS + token: TLS health check not SERVING")
            # Refused handshakes look transient to gRPC: short deadlines for the probes that must fail.
            if health(tool, port, name, ["--timeout", "2"]) == 0:
                errors.append("symbolizer-sim with TLS: a plaintext health check got through")
            if health(tool, port, name, ["--timeout", "2", "--tls_ca", f"{tls}/other-ca.pem"]) == 0:
                errors.append("symbolizer-sim with TLS: a probe trusting another CA got through")
        finally:
            stop(proc, "symbolizer-sim (TLS)", errors)
        cli = os.path.normpath(os.path.join(bin_dir, "..", "client", "symbolizer"))
        if os.path.exists(cli):
            check_tls_topology(root, bin_dir, cli, tls, errors)
        # A token without TLS is a configuration error, reported at start (exit 2).
        bad = subprocess.run([sim_bin, "--listen", "127.0.0.1:0", "--auth_token_file",
                              f"{tls}/token.txt"], capture_output=True, text=True, timeout=60)
        if bad.returncode != 2 or "TLS" not in bad.stderr:
            errors.append(f"symbolizer-sim --auth_token_file without TLS: exit {bad.returncode}, "
                          f"{bad.stderr[:200]!r}")


def check_tls_topology(root, bin_dir, cli, tls, errors):
    """Simulator, grounder and planner all behind TLS and the token, the planner reaching the
    other two with its --upstream_* flags; the CLI (and the Python client) plan through it with
    the CA and the token."""
    secure = ["--tls_cert", f"{tls}/server.pem", "--tls_key", f"{tls}/server.key",
              "--auth_token_file", f"{tls}/token.txt"]
    upstream = ["--upstream_tls_ca", f"{tls}/ca.pem",
                "--upstream_auth_token_file", f"{tls}/token.txt"]
    procs = []
    try:
        sim, sim_port, _ = start([os.path.join(bin_dir, "symbolizer-sim"), "--listen",
                                  "127.0.0.1:0"] + secure)
        procs.append(("symbolizer-sim (TLS)", sim))
        grd, grd_port, _ = start([os.path.join(bin_dir, "symbolizer-grounder"), "--listen",
                                  "127.0.0.1:0"] + secure)
        procs.append(("symbolizer-grounder (TLS)", grd))
        pln, pln_port, _ = start([os.path.join(bin_dir, "symbolizer-planner"), "--listen",
                                  "127.0.0.1:0", "--sim", f"localhost:{sim_port}",
                                  "--grounder", f"localhost:{grd_port}"] + secure + upstream)
        procs.append(("symbolizer-planner (TLS)", pln))
        data = os.path.join(root, "..", "shared", "data", "pddlgym")
        plan = [cli, "plan", "--planner", f"localhost:{pln_port}", "--format", "json",
                "--domain", os.path.join(data, "blocks.pddl"),
                "--problem", os.path.join(data, "blocks", "problem1.pddl"), "--deadline", "60"]
        ok = subprocess.run(plan + ["--tls_ca", f"{tls}/ca.pem",
                                    "--auth_token_file", f"{tls}/token.txt"],
                            capture_output=True, text=True, timeout=120)
        if ok.returncode != 0 or '"SOLVED"' not in ok.stdout:
            errors.append(f"TLS topology: plan with CA and token: exit {ok.returncode}, "
                          f"{(ok.stdout + ok.stderr)[:300]!r}")
        no_token = subprocess.run(plan + ["--tls_ca", f"{tls}/ca.pem"], capture_output=True,
                                  text=True, timeout=120)
        if no_token.returncode != 2 or "UNAUTHENTICATED" not in no_token.stderr.upper():
            errors.append(f"TLS topology: plan without token: exit {no_token.returncode}, "
                          f"{no_token.stderr[:300]!r}")
        embedded = subprocess.run([cli, "plan", "--tls_ca", f"{tls}/ca.pem"] + plan[4:],
                                  capture_output=True, text=True, timeout=120)
        if embedded.returncode != 2 or "running services" not in embedded.stderr:
            errors.append(f"CLI: TLS flags without a service address: exit "
                          f"{embedded.returncode}, {embedded.stderr[:200]!r}")
        # The Python client, when this build generated its stubs.
        stubs = os.path.normpath(os.path.join(bin_dir, "..", "client", "python", "gen"))
        if os.path.isdir(stubs):
            py = subprocess.run(
                ["/usr/bin/python3", os.path.join(root, "client", "python", "plan_client.py"),
                 "--planner", f"localhost:{pln_port}", "--stubs", stubs, "--health",
                 "--domain", os.path.join(data, "blocks.pddl"),
                 "--problem", os.path.join(data, "blocks", "problem1.pddl"),
                 "--tls-ca", f"{tls}/ca.pem", "--auth-token-file", f"{tls}/token.txt"],
                capture_output=True, text=True, timeout=120)
            if py.returncode != 0 or "SOLVED" not in py.stdout:
                errors.append(f"TLS topology: Python client with CA and token: exit "
                              f"{py.returncode}, {(py.stdout + py.stderr)[:300]!r}")
    except RuntimeError as e:
        errors.append(f"TLS topology: {e}")
    finally:
        for name, proc in reversed(procs):
            stop(proc, name, errors)


def check_runtime_libs(root, bin_dir, errors):
    """runtime-libs.sh copies a binary's libraries as plain files named by their sonames."""
    script = os.path.join(root, "deploy", "docker", "runtime-libs.sh")
    with tempfile.TemporaryDirectory() as out:
        run = subprocess.run([script, out, os.path.join(bin_dir, "symbolizer-sim")],
                             capture_output=True, text=True, timeout=300)
        libs = sorted(os.listdir(out))
        links = [n for n in libs if os.path.islink(os.path.join(out, n))]
        if (run.returncode != 0 or links or "libc.so.6" not in libs
                or not any(n.startswith("libgrpc++.so.") for n in libs)):
            errors.append(f"runtime-libs.sh: exit {run.returncode}, {libs[:8]}, symlinks "
                          f"{links[:3]} ({run.stderr[:300]})")


# ---------------------------------------------------------------------------------------------

def health_service_names(root):
    """Binary -> the name its service reports health under (from server/*/*_service.h)."""
    names = {}
    for binary, header, const in (
            ("symbolizer-planner", "server/planner/planner_service.h", "kPlannerServiceName"),
            ("symbolizer-grounder", "server/grounding/grounding_service.h", "kGroundingServiceName"),
            ("symbolizer-sim", "server/simulator/simulator_service.h", "kSimulatorServiceName")):
        with open(os.path.join(root, header), encoding="utf-8") as f:
            m = re.search(const + r'\[\]\s*=\s*"([^"]+)"', f.read())
        if not m:
            raise RuntimeError(f"{header}: no {const}")
        names[binary] = m.group(1)
    return names


def load(root):
    with open(os.path.join(root, "deploy/compose/docker-compose.yml"), encoding="utf-8") as f:
        # ${VAR:-default} as Compose reads it with VAR unset.
        compose = yaml.safe_load(re.sub(r"\$\{[A-Za-z_][A-Za-z0-9_]*:-([^}]*)\}", r"\1", f.read()))
    k8s_dir = os.path.join(root, "deploy/k8s")
    docs, kustomization = [], None
    for path in sorted(glob.glob(os.path.join(k8s_dir, "*.yaml"))):
        with open(path, encoding="utf-8") as f:
            loaded = [d for d in yaml.safe_load_all(f) if d]
        if os.path.basename(path) == "kustomization.yaml":
            kustomization = loaded[0]
        else:
            docs.extend(loaded)
    with open(os.path.join(root, "Dockerfile"), encoding="utf-8") as f:
        dockerfile = f.read()
    # The root CMakeLists.txt says which folders the image's build stage must copy.
    with open(os.path.join(root, "CMakeLists.txt"), encoding="utf-8") as f:
        cmake_text = f.read()
    return compose, docs, kustomization, k8s_dir, (dockerfile, cmake_text)


def run_static(compose, docs, kustomization, k8s_dir, build_files, flags, names):
    """`build_files`: the Dockerfile's text and the root CMakeLists.txt's."""
    errors = []
    check_compose(compose, flags, names, errors)
    check_k8s(docs, flags, names, errors)
    check_kustomization(k8s_dir, kustomization, errors)
    check_dockerfile(*build_files, errors)
    return errors


def self_check(compose, docs, kustomization, k8s_dir, build_files, flags, names):
    """Every mutation of the real files must be reported."""
    dockerfile, cmake_text = build_files

    def sim_services(c):
        return [s for s in c["services"].values() if s["command"][0] == "symbolizer-sim"]

    def deployment(d, binary):
        for doc in d:
            if doc.get("kind") == "Deployment":
                c = doc["spec"]["template"]["spec"]["containers"][0]
                if (c.get("command") or c.get("args"))[0] == binary:
                    return c
        raise RuntimeError(binary)

    def doc_of(d, kind, name):
        return next(doc for doc in d if doc.get("kind") == kind and doc["metadata"]["name"] == name)

    def pod_of(d, name):
        return doc_of(d, "Deployment", name)["spec"]["template"]["spec"]

    mutations = []

    def m_compose(label, fn):
        mutations.append((label, "compose", fn))

    def m_k8s(label, fn):
        mutations.append((label, "k8s", fn))

    m_compose("bogus flag", lambda c: sim_services(c)[0]["command"].append("--no_such_flag=1"))
    m_compose("flag without value", lambda c: sim_services(c)[0]["command"].append("--cache_capacity"))
    m_compose("healthcheck port", lambda c: c["services"]["grounder"]["healthcheck"]["test"].__setitem__(3, "127.0.0.1:1"))
    m_compose("one replica", lambda c: sim_services(c)[0].__setitem__("scale", 1))
    m_compose("top-level name", lambda c: c.__setitem__("name", "symbolizer"))
    m_compose("image built twice", lambda c: c["services"]["planner"].__setitem__(
        "build", sim_services(c)[0]["build"]))
    m_compose("another image", lambda c: c["services"]["grounder"].__setitem__("image", "x:1"))
    m_compose("sim by host:port", lambda c: c["services"]["planner"]["command"].__setitem__(
        c["services"]["planner"]["command"].index("dns:///sim:50052"), "sim:50052"))
    m_compose("sim container_name", lambda c: sim_services(c)[0].__setitem__("container_name", "s"))
    m_compose("planner on all interfaces", lambda c: c["services"]["planner"].__setitem__(
        "ports", ["50051:50051"]))
    m_compose("wrong health service", lambda c: sim_services(c)[0]["healthcheck"]["test"].__setitem__(5, "symbolizer.v1.PlannerService"))
    m_compose("root user", lambda c: c["services"]["planner"].__setitem__("user", "0"))
    m_compose("metrics port not exposed", lambda c: c["services"]["grounder"].__setitem__("expose", ["50053"]))
    m_compose("no metrics flag", lambda c: sim_services(c)[0].__setitem__("command", sim_services(c)[0]["command"][:5]))
    m_k8s("metrics annotation port", lambda d: [doc["spec"]["template"]["metadata"]["annotations"].__setitem__("prometheus.io/port", "1") for doc in d if doc.get("kind") == "Deployment" and doc["metadata"]["name"] == "symbolizer-sim"])
    m_k8s("metrics containerPort", lambda d: deployment(d, "symbolizer-planner")["ports"].pop())
    m_k8s("probe port", lambda d: deployment(d, "symbolizer-sim")["readinessProbe"]["grpc"].__setitem__("port", 1))
    m_k8s("no headless", lambda d: [doc["spec"].pop("clusterIP", None) for doc in d if doc.get("kind") == "Service"])
    m_k8s("no requests", lambda d: deployment(d, "symbolizer-grounder")["resources"].pop("requests"))
    m_k8s("bogus k8s flag", lambda d: deployment(d, "symbolizer-planner")["args"].extend(["--colour", "blue"]))
    m_k8s("no hpa", lambda d: [doc.__setitem__("kind", "Ignored") for doc in d if doc.get("kind") == "HorizontalPodAutoscaler"])
    m_k8s("exec probe", lambda d: deployment(d, "symbolizer-planner").__setitem__("livenessProbe", {"exec": {"command": ["true"]}}))
    m_k8s("replicas under the HPA", lambda d: doc_of(d, "Deployment", "symbolizer-sim")["spec"].__setitem__("replicas", 2))
    m_k8s("no PDB", lambda d: doc_of(d, "PodDisruptionBudget", "symbolizer-grounder").__setitem__("kind", "Ignored"))
    m_k8s("PDB blocks drains", lambda d: doc_of(d, "PodDisruptionBudget", "symbolizer-sim")["spec"].__setitem__("maxUnavailable", 0))
    m_k8s("no spread", lambda d: pod_of(d, "symbolizer-planner").pop("topologySpreadConstraints"))
    m_k8s("no seccomp", lambda d: pod_of(d, "symbolizer-sim")["securityContext"].pop("seccompProfile"))
    m_k8s("no appProtocol", lambda d: doc_of(d, "Service", "symbolizer-grounder")["spec"]["ports"][0].pop("appProtocol"))
    m_k8s("no NetworkPolicy", lambda d: doc_of(d, "NetworkPolicy", "symbolizer-sim").__setitem__("kind", "Ignored"))
    m_k8s("NetworkPolicy open", lambda d: doc_of(d, "NetworkPolicy", "symbolizer-grounder")["spec"]["ingress"][0].pop("from"))
    m_k8s("NetworkPolicy admits the part-of label", lambda d: doc_of(d, "NetworkPolicy", "symbolizer-sim")["spec"]["ingress"][0]["from"][0].__setitem__(
        "podSelector", {"matchLabels": {"app.kubernetes.io/part-of": "symbolizer"}}))

    baseline = run_static(compose, docs, kustomization, k8s_dir, build_files, flags, names)
    if baseline:
        print("self-check: the real files must pass first:", *baseline, sep="\n  ")
        return 1
    missed = []
    for label, target, fn in mutations:
        c, d = copy.deepcopy(compose), copy.deepcopy(docs)
        fn(c if target == "compose" else d)
        if not run_static(c, d, kustomization, k8s_dir, build_files, flags, names):
            missed.append(label)
    bad_docker = dockerfile.replace("USER 10001:10001", "USER root")
    if not run_static(compose, docs, kustomization, k8s_dir, (bad_docker, cmake_text), flags,
                      names):
        missed.append("Dockerfile root user")
    no_cmake = dockerfile.replace("COPY cmake /src/cmake\n", "")
    if no_cmake == dockerfile or not run_static(compose, docs, kustomization, k8s_dir,
                                                (no_cmake, cmake_text),
                                                flags, names):
        missed.append("Dockerfile without cmake/")
    whole = dockerfile.replace("COPY core /src/core", "COPY . /src")
    if whole == dockerfile or not run_static(compose, docs, kustomization, k8s_dir,
                                             (whole, cmake_text),
                                             flags, names):
        missed.append("Dockerfile COPY .")
    if missed:
        print("self-check FAILED; mutations not caught:", ", ".join(missed))
        return 1
    print(f"self-check ok: {len(mutations) + 3} mutations caught")
    return 0


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--root", required=True)
    parser.add_argument("--bin-dir", required=True, help="folder with the three service binaries")
    parser.add_argument("--self-check", action="store_true")
    args = parser.parse_args()
    tool = os.path.join(args.root, "deploy", "health", HEALTH_TOOL)
    flags = {b: binary_flags(os.path.join(args.bin_dir, b)) for b in BINARIES}
    names = health_service_names(args.root)
    compose, docs, kustomization, k8s_dir, build_files = load(args.root)
    if args.self_check:
        return self_check(compose, docs, kustomization, k8s_dir, build_files, flags, names)
    errors = run_static(compose, docs, kustomization, k8s_dir, build_files, flags, names)
    check_live(args.bin_dir, tool, names, errors)
    check_live_tls(args.root, args.bin_dir, tool, names, errors)
    check_runtime_libs(args.root, args.bin_dir, errors)
    for e in errors:
        print(e)
    if errors:
        print(f"{len(errors)} deployment problem(s)")
        return 1
    print("deployment files match the binaries")
    return 0


if __name__ == "__main__":
    sys.exit(main())
