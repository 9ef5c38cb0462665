# Symbolizer on one machine: the planner, the grounding service and two simulator replicas, all
# from the one image built by the top-level Dockerfile. The planner fans Expand batches out to
# both replicas (--sim twice). Each service is health-checked through the standard gRPC health
# service (symbolizer-health, shipped in the image). Run from the repository root:
#
#   docker compose -f deploy/compose/docker-compose.yml up --build -d
#   docker compose -f deploy/compose/docker-compose.yml ps        # all four "healthy"
#
# then plan through the published planner port 50051 (see docs/deploy.md).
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
    command: ["symbolizer-sim", "--listen", "0.0.0.0:50052", "--cache_capacity", "64"]
    expose: ["50052"]
    healthcheck:
      test: ["CMD", "symbolizer-health", "--addr", "127.0.0.1:50052",
             "--service", "symbolizer.v1.SimulatorService"]
      interval: 10s
      timeout: 5s
      retries: 5
      start_period: 10s

  sim-2:
    <<: *symbolizer
    command: ["symbolizer-sim", "--listen", "0.0.0.0:50052", "--cache_capacity", "64"]
    expose: ["50052"]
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
    command: ["symbolizer-grounder", "--listen", "0.0.0.0:50053", "--backend", "oracle"]
    expose: ["50053"]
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
              "--max_concurrent_plans", "4", "--max_queued_plans", "16"]
    ports: ["50051:50051"]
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
