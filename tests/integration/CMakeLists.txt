if(NOT SYMBOLIZER_WITH_GRPC)
  return()
endif()

# The three real binaries on loopback ports.
symbolizer_test(NAME integration_services_test SRCS services_test.cc
  DEPS sym_client sym_health_proto sym_proto_convert LABELS integration)
add_dependencies(integration_services_test symbolizer-sim symbolizer-grounder symbolizer-planner)

# The three services in one process (the CLI's embedded default).
symbolizer_test(NAME integration_embedded_test SRCS embedded_test.cc
  DEPS sym_embedded sym_client LABELS integration)

# The `symbolizer` binary itself.
# giflib decodes the plan GIFs independently of our encoder.
find_package(GIF REQUIRED)
symbolizer_test(NAME integration_cli_test SRCS cli_test.cc
  DEPS sym_embedded sym_render GIF::GIF nlohmann_json::nlohmann_json LABELS integration)
add_dependencies(integration_cli_test symbolizer_cli)

# Fan-out and fail-over: two real simulator replicas, one killed mid-plan.
symbolizer_test(NAME integration_failover_test SRCS failover_test.cc
  DEPS sym_client sym_proto_convert LABELS integration)
add_dependencies(integration_failover_test symbolizer-sim symbolizer-grounder symbolizer-planner)

# Deadlines and cancellation of Plan: an in-process planner service over two real replicas.
symbolizer_test(NAME integration_cancel_test SRCS cancel_test.cc
  DEPS sym_planner_service sym_client LABELS integration)
add_dependencies(integration_cancel_test symbolizer-sim)

# Issue 14: bad files through the CLI, limit flags and SIGTERM of symbolizer-sim, a stalled replica.
symbolizer_test(NAME integration_hardening_test SRCS hardening_test.cc
  DEPS sym_client sym_proto_convert LABELS integration)
add_dependencies(integration_hardening_test symbolizer-sim symbolizer_cli)
