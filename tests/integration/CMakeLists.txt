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
symbolizer_test(NAME integration_cli_test SRCS cli_test.cc
  DEPS sym_embedded nlohmann_json::nlohmann_json LABELS integration)
add_dependencies(integration_cli_test symbolizer_cli)

# The Python example client against live servers (stubs generated at build time).
if(TARGET sym_python_stubs)
  add_test(NAME integration_python_client_test
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_python_client.py
      --bin-dir ${PROJECT_BINARY_DIR}/server
      --stubs ${SYM_PYTHON_STUBS_DIR}
      --client ${PROJECT_SOURCE_DIR}/client/python/plan_client.py
      --data ${SYMBOLIZER_SHARED_DIR}/data/pddlgym)
  set_tests_properties(integration_python_client_test PROPERTIES LABELS integration TIMEOUT 300)
endif()
