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
add_dependencies(integration_cli_test symbolizer_cli symbolizer-sim symbolizer-grounder symbolizer-planner)

# Fan-out and fail-over: two real simulator replicas, one killed mid-plan.
symbolizer_test(NAME integration_failover_test SRCS failover_test.cc
  DEPS sym_client sym_proto_convert LABELS integration)
add_dependencies(integration_failover_test symbolizer-sim symbolizer-grounder symbolizer-planner)

# Deadlines and cancellation of Plan: an in-process planner service over two real replicas.
symbolizer_test(NAME integration_cancel_test SRCS cancel_test.cc
  DEPS sym_planner_service sym_client LABELS integration)
add_dependencies(integration_cancel_test symbolizer-sim)

# Truthful readiness: the planner binary's health and plans follow its upstreams.
symbolizer_test(NAME integration_readiness_test SRCS readiness_test.cc
  DEPS sym_client sym_health_proto LABELS integration)
add_dependencies(integration_readiness_test symbolizer-sim symbolizer-grounder symbolizer-planner)

# Balancing that follows the fleet: replicas added behind one DNS name get Expand calls.
add_test(NAME integration_dns_fleet_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dns_fleet_test.py
    --bin-dir ${PROJECT_BINARY_DIR}/server --cli ${PROJECT_BINARY_DIR}/client/symbolizer
    --data ${SYMBOLIZER_SHARED_DIR}/data/pddlgym)
set_tests_properties(integration_dns_fleet_test PROPERTIES
  LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77)
# Issue 14: bad files through the CLI, limit flags and SIGTERM of symbolizer-sim, a stalled replica.
symbolizer_test(NAME integration_hardening_test SRCS hardening_test.cc
  DEPS sym_client sym_proto_convert sym_simulator_service sym_worlds LABELS integration)
add_dependencies(integration_hardening_test symbolizer-sim symbolizer_cli)
# Discovery (issue #15 item 5): built-in domains from ListWorlds planned with an empty
# domain_pddl, and the grounder's Describe directly and through the planner (fake VLM endpoint).
if(TARGET sym_fake_vlm_server)
  symbolizer_test(NAME integration_discovery_test SRCS discovery_test.cc
    DEPS sym_client sym_proto_convert sym_pddl sym_fake_vlm_server nlohmann_json::nlohmann_json
    LABELS integration)
  add_dependencies(integration_discovery_test symbolizer-sim symbolizer-grounder
    symbolizer-planner)
endif()
