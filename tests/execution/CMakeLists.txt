# Closed-loop execution through the public RPC on loopback.
if(NOT SYMBOLIZER_WITH_GRPC)
  return()
endif()

symbolizer_test(NAME execution_service_test SRCS execution_service_test.cc
  DEPS sym_embedded sym_execution_service sym_client sym_worlds LABELS integration TIMEOUT 300)

# `symbolizer execute`, the binary: disturbances, replans, the GIF, bad flags.
add_test(NAME execution_cli_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_execute_command.py
    --cli ${PROJECT_BINARY_DIR}/client/symbolizer --data ${SYMBOLIZER_SHARED_DIR}/data/pddlgym)
set_tests_properties(execution_cli_test PROPERTIES LABELS integration TIMEOUT 300)
