# Typed gRPC clients, the remote SimulatorPort/Grounder, the `symbolizer` CLI and the Python
# example client's stubs.
if(NOT SYMBOLIZER_WITH_GRPC)
  return()
endif()

add_library(sym_client
  channel.cc simulator_client.cc grounding_client.cc planner_client.cc remote_simulator.cc
  execution_client.cc)
target_link_libraries(sym_client PUBLIC sym_proto sym_proto_convert sym_health_proto sym_grounding sym_task
  absl::synchronization absl::flat_hash_map)

# The simulated robot of `symbolizer execute` and `eval execution` (true world + disturbances).
# robot_run: the execution loop both share.
add_library(sym_robot simulated_robot.cc robot_run.cc)
target_link_libraries(sym_robot PUBLIC sym_client sym_planner sym_pddl sym_task absl::strings
  nlohmann_json::nlohmann_json)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
# The evaluation harness; its `eval` command joins the CLI (client/cli/CMakeLists.txt).
add_subdirectory(eval)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()
