# Symbolizer on one machine: the planner, the grounding service and N simulator replicas (2 by
# default), all from the one image the top-level Dockerfile builds (only the sim service has a
# `build:`, the others use its image). Works with Compose v1.29 (Debian's docker-compose) and
# v2 (`docker compose`) alike. From the repository root (docs/deploy.md):
#
#   F=deploy/compose/docker-compose.yml
#   docker-compose -p symbolizer -f $F build
#   docker-compose -p symbolizer -f $F up -d
#   docker-compose -p symbolizer -f $F up -d --no-deps --scale sim=3 sim     # three simulators
#
# (v2: `docker compose` for `docker-compose`.) The planner reaches the simulators by one DNS
# name (--sim dns:///sim:50052): the network's DNS returns every replica and the planner
# spreads Expand batches over them with round_robin; a running planner picks up replicas added
# later within seconds, as it looks the name up every 2 s (docs/deploy.md, "Scaling the
# simulators"). Only the
# planner's port is published, on 127.0.0.1 (plaintext: never on every interface;
# docs/deploy.md says how with TLS). Every service serves Prometheus metrics at /metrics on its
# 909x port (on the compose network), is health-checked through the standard gRPC health
# service (symbolizer-health, in the image) and logs one JSON line per RPC to stderr
# (docker-compose logs).

x-symbolizer: &symbolizer
  image: symbolizer:latest
  restart: unless-stopped
  init: true
  stop_signal: SIGTERM
  stop_grace_period: 15s
  read_only: true
  tmpfs: ["/tmp"]
  user: "10001:10001"

services:
  sim:
    <<: *symbolizer
    build:
      context: ../..
      dockerfile: Dockerfile
      # apt inside the build reaches the mirror also where Docker has no default bridge.
      network: host
    scale: 2
    # The planner looks `sim` up every 2 s, so a replica added with --scale gets its share within
    # seconds; connections older than 30 s are recycled too, for clients that do not (gRPC
    # re-resolves a name when a connection closes).
    command: ["symbolizer-sim", "--listen", "0.0.0.0:50052", "--cache_capacity", "64",
              "--metrics_listen", "0.0.0.0:9092", "--max_connection_age_seconds", "30"]
    expose: ["50052", "9092"]
    healthcheck:
      test: ["CMD", "symbolizer-health", "--addr", "127.0.0.1:50052",
             "--service", "symbolizer.v1.SimulatorService"]
      interval: 5s
      timeout: 10s  # a Python start inside the container, on a busy host
      retries: 5
      start_period: 10s

  grounder:
    <<: *symbolizer
    # The offline oracle backend; for a VLM see docs/deploy.md (--backend vlm --vlm_* flags).
    command: ["symbolizer-grounder", "--listen", "0.0.0.0:50053", "--backend", "oracle",
              "--metrics_listen", "0.0.0.0:9093"]
    expose: ["50053", "9093"]
    depends_on: [sim]  # not a runtime need: the sim service builds the image they share
    healthcheck:
      test: ["CMD", "symbolizer-health", "--addr", "127.0.0.1:50053",
             "--service", "symbolizer.v1.GroundingService"]
      interval: 5s
      timeout: 10s  # a Python start inside the container, on a busy host
      retries: 5
      start_period: 10s

  planner:
    <<: *symbolizer
    command: ["symbolizer-planner", "--listen", "0.0.0.0:50051",
              "--grounder", "grounder:50053",
              "--sim", "dns:///sim:50052",
              "--max_concurrent_plans", "4", "--max_queued_plans", "16",
              "--metrics_listen", "0.0.0.0:9091"]
    ports: ["127.0.0.1:${SYMBOLIZER_PLANNER_PORT:-50051}:50051"]
    expose: ["9091"]
    depends_on:
      sim: {condition: service_healthy}
      grounder: {condition: service_healthy}
    healthcheck:
      test: ["CMD", "symbolizer-health", "--addr", "127.0.0.1:50051",
             "--service", "symbolizer.v1.PlannerService"]
      interval: 5s
      timeout: 10s  # a Python start inside the container, on a busy host
      retries: 5
      start_period: 10s
