# The three services: thin gRPC adapters over core and sim, their binaries, and the embedded
# all-in-one-process wiring used by the CLI and the integration tests.
if(NOT SYMBOLIZER_WITH_GRPC)
  return()
endif()

add_library(sym_server_common common/status.cc common/server_runner.cc common/worker_pool.cc
  common/credentials.cc common/memory.cc common/metrics.cc common/rpc_observer.cc
  common/shutdown.cc)
target_link_libraries(sym_server_common PUBLIC gRPC::grpc++ gRPC::grpc++_reflection sym_util
  sym_health_proto
  prometheus-cpp::core prometheus-cpp::pull nlohmann_json::nlohmann_json absl::strings
  absl::str_format absl::time absl::random_random absl::synchronization)

# Flags shared by the mains (--listen, --max_message_bytes, ...).
add_library(sym_server_main common/main_util.cc)
target_link_libraries(sym_server_main PUBLIC sym_server_common absl::flags)

add_library(sym_simulator_service simulator/simulator_service.cc)
target_link_libraries(sym_simulator_service PUBLIC sym_server_common sym_proto sym_proto_convert
  sym_worlds)

add_library(sym_grounding_service grounding/grounding_service.cc)
target_link_libraries(sym_grounding_service PUBLIC sym_server_common sym_proto sym_proto_convert
  sym_grounding)

# --backend, --noise_*, --vlm_* (symbolizer-grounder and the CLI's embedded mode).
add_library(sym_grounder_flags grounding/grounder_flags.cc)
target_link_libraries(sym_grounder_flags PUBLIC sym_grounders absl::flags)

add_library(sym_planner_service planner/planner_service.cc planner/upstream_health.cc
  planner/replica_metrics.cc)
target_link_libraries(sym_planner_service PUBLIC sym_server_common sym_proto sym_proto_convert
  sym_execution_convert sym_client sym_planner sym_health_proto absl::synchronization)

add_library(sym_execution_service execution/execution_service.cc)
target_link_libraries(sym_execution_service PUBLIC sym_server_common sym_proto
  sym_execution_convert sym_client absl::synchronization)

add_library(sym_embedded embedded/embedded_services.cc)
target_link_libraries(sym_embedded PUBLIC sym_simulator_service sym_grounding_service
  sym_planner_service sym_execution_service sym_client sym_grounders)

add_executable(symbolizer-sim simulator/simulator_main.cc)
target_link_libraries(symbolizer-sim PRIVATE sym_simulator_service sym_server_main absl::flags_parse)
add_executable(symbolizer-grounder grounding/grounding_main.cc)
target_link_libraries(symbolizer-grounder PRIVATE sym_grounding_service sym_grounder_flags
  sym_server_main absl::flags_parse)
add_executable(symbolizer-planner planner/planner_main.cc)
target_link_libraries(symbolizer-planner PRIVATE sym_planner_service sym_execution_service
  sym_grounding_service sym_server_main sym_worlds absl::flags_parse)
