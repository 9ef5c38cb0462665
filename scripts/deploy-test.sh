#!/usr/bin/env bash
# The deployment tested for real, end to end, with a real Docker engine (docs/deploy.md):
#   1. a Docker engine: the running one, or ../shared/tools/local-docker.sh starts one;
#   2. compose builds the one image (timed; its size printed);
#   3. compose brings up the planner, the grounder and two simulators; every health check
#      passes and every /metrics endpoint answers;
#   4. plans through the planner's published port with the CLI (from the image, on the host
#      network) and with the Python client (client/python/plan_client.py, /usr/bin/python3);
#   5. `--scale sim=3`: in the 10 s after it is healthy, the new simulator serves at least a
#      quarter of the Expand calls (their /metrics);
#   6. kills one simulator and plans again;
#   7. tears everything down (and stops the engine if it started it).
#
#   scripts/deploy-test.sh            (as root, or a user allowed to use Docker)
#
# Environment: COMPOSE ("docker-compose" or "docker compose"; default: whichever is installed),
# SYMBOLIZER_SHARED_DIR (data and tools, default ../shared), PLANNER_PORT (published on
# 127.0.0.1, default a free one), MAX_IMAGE_MB (the image size target, default 300). Exit
# status 0 when every step passed; a failed check is reported and the later steps still run.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
shared="${SYMBOLIZER_SHARED_DIR:-$root/../shared}"
data="$shared/data/pddlgym"
compose_file="$root/deploy/compose/docker-compose.yml"
project="symbolizer-e2e"
max_image_mb="${MAX_IMAGE_MB:-300}"
work="$(mktemp -d /tmp/symbolizer-deploy-test.XXXXXX)"
t0=$(date +%s)
engine_started=0
failures=0

log() { printf '[deploy-test %4ds] %s\n' "$(($(date +%s) - t0))" "$*"; }
fail() { log "FAIL: $*"; failures=$((failures + 1)); }
die() { log "FAIL: $*"; exit 1; }

if [ -z "${COMPOSE:-}" ]; then
  if command -v docker-compose > /dev/null; then COMPOSE="docker-compose";
  else COMPOSE="docker compose"; fi
fi
# The planner's host port: given, or a free one (so a deployment already on 50051 is left alone).
free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0))
print(s.getsockname()[1])'
}
port="${PLANNER_PORT:-$(free_port)}"
export SYMBOLIZER_PLANNER_PORT="$port"
compose() { $COMPOSE -p "$project" -f "$compose_file" "$@"; }

cleanup() {
  local rc=$?
  trap - EXIT
  if docker info > /dev/null 2>&1; then
    log "teardown: compose down"
    compose down --volumes --remove-orphans --timeout 20 > "$work/down.log" 2>&1 ||
      { log "compose down failed:"; cat "$work/down.log"; }
    left="$(docker ps -aq --filter "label=com.docker.compose.project=$project")"
    [ -z "$left" ] || { log "containers left behind: $left"; rc=1; }
  fi
  if [ "$engine_started" = 1 ]; then
    log "teardown: stopping the Docker engine this script started"
    "$shared/tools/local-docker.sh" stop
  fi
  rm -rf "$work"
  log "total wall time $(($(date +%s) - t0)) s; $([ "$rc" = 0 ] && echo PASSED || echo FAILED)"
  exit "$rc"
}
trap cleanup EXIT

# --- 1. engine ----------------------------------------------------------------------------
if docker info > /dev/null 2>&1; then
  log "engine: a Docker engine is running ($(docker version --format '{{.Server.Version}}'))"
else
  [ -x "$shared/tools/local-docker.sh" ] ||
    die "no Docker engine running and no $shared/tools/local-docker.sh"
  log "engine: none running; starting one with $shared/tools/local-docker.sh"
  engine_started=1
  "$shared/tools/local-docker.sh" start > "$work/engine.log" 2>&1 ||
    { cat "$work/engine.log"; die "the engine did not start"; }
  tail -n 1 "$work/engine.log"
fi
log "compose: $($COMPOSE version 2>/dev/null | head -n 1)"
compose config -q || die "compose rejects $compose_file"

# --- 2. the image, built once -------------------------------------------------------------
log "build: compose build (the sim service builds symbolizer:latest; the others reuse it)"
b0=$(date +%s)
if ! compose build > "$work/build.log" 2>&1; then
  tail -n 40 "$work/build.log"
  die "image build failed"
fi
build_s=$(($(date +%s) - b0))
steps="$(grep -c '^Step ' "$work/build.log" || true)"
cached="$(grep -c 'Using cache' "$work/build.log" || true)"
size_bytes="$(docker image inspect symbolizer:latest --format '{{.Size}}')"
size_mb=$((size_bytes / 1000 / 1000))
log "build: ${build_s} s (${cached} of ${steps} steps from the layer cache);" \
  "image symbolizer:latest ${size_mb} MB"
[ "$size_mb" -le "$max_image_mb" ] || fail "image is ${size_mb} MB, more than ${max_image_mb} MB"

# --- 3. up, healthy, metrics --------------------------------------------------------------
log "up: planner on 127.0.0.1:$port"
compose up -d > "$work/up.log" 2>&1 || { cat "$work/up.log"; die "compose up failed"; }

containers() { docker ps -q --filter "label=com.docker.compose.project=$project" \
  ${1:+--filter "label=com.docker.compose.service=$1"} | sort; }
name_of() { docker inspect --format '{{.Name}}' "$1" | sed 's#^/##'; }

# wait_healthy N: until N containers run and all report healthy (90 s at most).
wait_healthy() {
  local want=$1 deadline=$(($(date +%s) + 90)) states
  while :; do
    states="$(for c in $(containers); do
      docker inspect --format '{{.State.Health.Status}}' "$c"
    done)"
    if [ "$(grep -c '^healthy$' <<< "$states")" -ge "$want" ] &&
       ! grep -qv '^healthy$' <<< "$states"; then
      return 0
    fi
    [ "$(date +%s)" -lt "$deadline" ] || { compose ps; return 1; }
    sleep 2
  done
}
u0=$(date +%s)
wait_healthy 4 || die "not all four containers became healthy"
log "up: all four containers healthy $(($(date +%s) - u0)) s after compose up"

# Per service: its gRPC port, health service name and metrics port.
declare -A grpc_port=([planner]=50051 [sim]=50052 [grounder]=50053)
declare -A health_name=([planner]=symbolizer.v1.PlannerService [sim]=symbolizer.v1.SimulatorService
                        [grounder]=symbolizer.v1.GroundingService)
declare -A metrics_port=([planner]=9091 [sim]=9092 [grounder]=9093)

metrics_of() {  # metrics_of CONTAINER SERVICE: its /metrics text, fetched inside the container
  docker exec "$1" python3 -c 'import sys, urllib.request
print(urllib.request.urlopen(sys.argv[1], timeout=5).read().decode())' \
    "http://127.0.0.1:${metrics_port[$2]}/metrics"
}
expand_calls() {  # Expand calls a simulator container has served
  metrics_of "$1" sim | awk '
    /^grpc_server_call_started_total\{/ && /grpc_method="symbolizer.v1.SimulatorService\/Expand"/ { s += $NF }
    END { printf "%d\n", s }'
}

for svc in planner grounder sim; do
  for c in $(containers "$svc"); do
    n="$(name_of "$c")"
    out="$(docker exec "$c" symbolizer-health --addr "127.0.0.1:${grpc_port[$svc]}" \
           --service "${health_name[$svc]}" 2>&1)" || fail "$n: health check: $out"
    text="$(metrics_of "$c" "$svc")" || { fail "$n: /metrics does not answer"; continue; }
    series="$(grep -vc '^#' <<< "$text" || true)"
    grep -q '^# TYPE ' <<< "$text" || fail "$n: /metrics is not Prometheus text"
    log "health: $n: $out; /metrics on :${metrics_port[$svc]}: $series series"
  done
done
out="$(/usr/bin/python3 "$root/deploy/health/symbolizer-health" --addr "127.0.0.1:$port" \
       --service symbolizer.v1.PlannerService 2>&1)" || fail "published port: $out"
log "health: from the host through the published port: $out"

# --- 4. plans through the published port --------------------------------------------------
plan_cli() {  # plan_cli PROBLEM: the CLI in the image, on the host network, to 127.0.0.1:$port
  docker run --rm --network host --read-only --user 10001:10001 -v "$data:/data:ro" \
    symbolizer:latest symbolizer plan --planner "127.0.0.1:$port" --deadline 120 \
    --domain /data/blocks.pddl --problem "/data/blocks/$1.pddl" --format json
}
plan_ok() {  # plan_ok LABEL PROBLEM: one CLI plan that must be SOLVED
  local out  # the JSON answer alone: progress lines ("plan 1: 6 steps ...") go to stderr
  if out="$(plan_cli "$2" 2> "$work/plan.err")" && grep -q '"SOLVED"' <<< "$out"; then
    log "plan ($1, CLI): blocks/$2 $(/usr/bin/python3 -c 'import json, sys
d = json.loads(sys.stdin.read())
print("%s, %d steps, validated %s, %d successor calls" % (d["outcome"], d["plan_length"],
      d["validated"], d["stats"]["successor_calls"]))' <<< "$out")"
  else
    fail "plan ($1, CLI): blocks/$2: $(head -c 400 <<< "$out") $(head -c 400 "$work/plan.err")"
  fi
}
plan_ok "two simulators" problem1

mkdir -p "$work/stubs"
if /usr/bin/python3 -m grpc_tools.protoc --proto_path="$root/proto" --python_out="$work/stubs" \
     --grpc_python_out="$work/stubs" "$root"/proto/symbolizer/v1/*.proto \
     "$root/proto/grpc_health/v1/health.proto" 2> "$work/protoc.log"; then
  if out="$(/usr/bin/python3 "$root/client/python/plan_client.py" --planner "127.0.0.1:$port" \
            --stubs "$work/stubs" --health --domain "$data/blocks.pddl" \
            --problem "$data/blocks/problem3.pddl" 2>&1)" && grep -q SOLVED <<< "$out"; then
    log "plan (Python client): blocks/problem3 SOLVED"
  else
    fail "plan (Python client): $(head -c 400 <<< "$out")"
  fi
else
  fail "Python stubs: $(cat "$work/protoc.log") (python3-grpc-tools, scripts/debian-packages.txt)"
fi

# --- 5. scale out -------------------------------------------------------------------------
# Expand calls per simulator container (of the current set) since `mark`.
declare -A before
mark() { before=(); for c in $(containers sim); do before[$c]="$(expand_calls "$c")"; done; }
report() {  # prints "name:+delta ..." and returns 0 when every simulator got calls
  local all=0 line="" d
  for c in $(containers sim); do
    d=$(($(expand_calls "$c") - ${before[$c]:-0}))
    line+=" $(name_of "$c"):+$d"
    [ "$d" -gt 0 ] || all=1
  done
  echo "$line"
  return $all
}
plan_round() {
  for p in problem1 problem3 problem5; do plan_cli "$p" > /dev/null 2>&1 || true; done
}

# --no-deps ... sim: only the simulators change; the running planner is left as it is.
old_sims="$(containers sim)"
log "scale: compose up -d --no-deps --no-recreate --scale sim=3 sim"
compose up -d --no-deps --no-recreate --scale sim=3 sim > "$work/scale.log" 2>&1 ||
  { cat "$work/scale.log"; die "scaling failed"; }
wait_healthy 5 || die "the third simulator did not become healthy"
log "scale: three simulators healthy: $(for c in $(containers sim); do name_of "$c"; done | xargs)"
mark
# The planner looks `sim` up every 2 s: in the 10 s after the new replica is healthy it must
# serve at least a quarter of the Expand calls (a fair share is a third).
deadline=$(($(date +%s) + 10))
while [ "$(date +%s)" -lt "$deadline" ]; do plan_round; done
counts="$(report || true)"
total=0
fresh=0
for c in $(containers sim); do
  d=$(($(expand_calls "$c") - ${before[$c]:-0}))
  total=$((total + d))
  grep -qx "$c" <<< "$old_sims" || fresh=$((fresh + d))
done
if [ "$total" -gt 0 ] && [ $((4 * fresh)) -ge "$total" ]; then
  log "scale: in the 10 s after it was healthy the new simulator served $fresh of $total" \
    "Expand calls:$counts"
else
  fail "scale: in the 10 s after it was healthy the new simulator served $fresh of $total" \
    "Expand calls (under a quarter):$counts"
fi

# --- 6. lose a simulator ------------------------------------------------------------------
victim="$(containers sim | head -n 1)"
log "failover: docker kill $(name_of "$victim")"
docker kill "$victim" > /dev/null
mark
plan_ok "one of three simulators killed" problem5
counts="$(report || true)"
log "failover: Expand calls per simulator since the kill:$counts"
state="$(docker inspect --format '{{.State.Status}}' "$victim")"
log "failover: the killed container is now $state"

log "summary: build ${build_s} s, image ${size_mb} MB, $failures failure(s)"
[ "$failures" = 0 ]
