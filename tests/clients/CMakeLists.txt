# Example clients in other languages, run against the three real service binaries on loopback.
if(NOT SYMBOLIZER_WITH_GRPC)
  return()
endif()

# Node.js client (client/node): the test runs `npm ci` into the build folder, then plans.
add_test(NAME clients_node_client_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_node_client.py
    --bin-dir ${PROJECT_BINARY_DIR}/server
    --client-dir ${PROJECT_SOURCE_DIR}/client/node
    --proto-dir ${PROJECT_SOURCE_DIR}/proto
    --work-dir ${CMAKE_CURRENT_BINARY_DIR}/node
    --data ${SYMBOLIZER_SHARED_DIR}/data/pddlgym)
set_tests_properties(clients_node_client_test PROPERTIES
  LABELS integration TIMEOUT 900 SKIP_RETURN_CODE 77)

# Python client (client/python) from the stubs generated at build time (sym_python_stubs).
if(TARGET sym_python_stubs)
  add_test(NAME clients_python_client_test
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_python_client.py
      --bin-dir ${PROJECT_BINARY_DIR}/server
      --stubs ${SYM_PYTHON_STUBS_DIR}
      --client ${PROJECT_SOURCE_DIR}/client/python/plan_client.py
      --data ${SYMBOLIZER_SHARED_DIR}/data/pddlgym)
  set_tests_properties(clients_python_client_test PROPERTIES LABELS integration TIMEOUT 300)

  # The Python robot controller (client/python/robot_controller.py): a closed-loop session.
  add_test(NAME clients_python_controller_test
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_python_controller.py
      --bin-dir ${PROJECT_BINARY_DIR}/server
      --stubs ${SYM_PYTHON_STUBS_DIR}
      --client ${PROJECT_SOURCE_DIR}/client/python/robot_controller.py
      --data ${SYMBOLIZER_SHARED_DIR}/data/pddlgym)
  set_tests_properties(clients_python_controller_test PROPERTIES LABELS integration TIMEOUT 300)
endif()

# The CLI's progress printer and plan pictures (client/cli) against a loopback simulator.
symbolizer_test(NAME clients_cli_pictures_test SRCS cli_pictures_test.cc
  ${PROJECT_SOURCE_DIR}/client/cli/progress.cc ${PROJECT_SOURCE_DIR}/client/cli/plan_picture.cc
  DEPS sym_embedded sym_client sym_render absl::str_format absl::time LABELS unit)
