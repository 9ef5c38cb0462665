# Symbolizer on one machine: the planner, the grounding service and two simulator replicas, all
# from the one image built by the top-level Dockerfile. The planner fans Expand batches out to
# both replicas (--sim twice). Each service is health-checked through the standard gRPC health
# service (symbolizer-health, shipped in the image). Run from the repository root:
#
#   docker compose -f deploy/compose/docker-compose.yml up --build -d
#   docker compose -f deploy/compose/docker-compose.yml ps        # all four "healthy"
#
# then plan through the published planner port 50051 (see docs/deploy.md). Every service serves
# Prometheus metrics at /metrics on its 909x port (exposed on the compose network for a
# Prometheus container to scrape) and logs one JSON line per RPC to stderr (docker compose logs).
name: symbolizer

x-symbolizer: &symbolizer
  image: symbolizer:latest
  build:
    context: ../..
    dockerfile: Dockerfile
  restart: unless-stopped
  init: true
  stop_signal: SIGTERM
  stop_grace_period: 15s
  read_only: true
  tmpfs: ["/tmp"]
  user: "10001:10001"

services:
  sim-1:
    <<: *symbolizer
    command: ["symbolizer-sim", "--listen", "0.0.0.0:50052", "--cache_capacity", "64",
              "--metrics_listen", "0.0.0.0:9092"]
    expose: ["50052", "9092"]
    healthcheck:
      test: ["CMD", "symbolizer-health", "--addr", "127.0.0.1:50052",
             "--service", "symbolizer.v1.SimulatorService"]
      interval: 10s
      timeout: 5s
      retries: 5
      start_period: 10s

  sim-2:
    <<: *symbolizer
    command: ["symbolizer-sim", "--listen", "0.0.0.0:50052", "--cache_capacity", "64",
              "--metrics_listen", "0.0.0.0:9092"]
    expose: ["50052", "9092"]
    healthcheck:
      test: ["CMD", "symbolizer-health", "--addr", "127.0.0.1:50052",
             "--service", "symbolizer.v1.SimulatorService"]
      interval: 10s
      timeout: 5s
      retries: 5
      start_period: 10s

  grounder:
    <<: *symbolizer
    # The offline oracle backend; for a VLM see docs/deploy.md (--backend vlm --vlm_* flags).
    command: ["symbolizer-grounder", "--listen", "0.0.0.0:50053", "--backend", "oracle",
              "--metrics_listen", "0.0.0.0:9093"]
    expose: ["50053", "9093"]
    healthcheck:
      test: ["CMD", "symbolizer-health", "--addr", "127.0.0.1:50053",
             "--service", "symbolizer.v1.GroundingService"]
      interval: 10s
      timeout: 5s
      retries: 5
      start_period: 10s

  planner:
    <<: *symbolizer
    command: ["symbolizer-planner", "--listen", "0.0.0.0:50051",
              "--grounder", "grounder:50053",
              "--sim", "sim-1:50052", "--sim", "sim-2:50052",
              "--max_concurrent_plans", "4", "--max_queued_plans", "16",
              "--metrics_listen", "0.0.0.0:9091"]
    ports: ["50051:50051"]
    expose: ["9091"]
    depends_on:
      sim-1: {condition: service_healthy}
      sim-2: {condition: service_healthy}
      grounder: {condition: service_healthy}
    healthcheck:
      test: ["CMD", "symbolizer-health", "--addr", "127.0.0.1:50051",
             "--service", "symbolizer.v1.PlannerService"]
      interval: 10s
      timeout: 5s
      retries: 5
      start_period: 10s
