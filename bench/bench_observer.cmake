# bench_observer: what the RPC observer (request ids, Prometheus counts and latencies, JSON RPC
# log) costs per call, measured side by side on one loopback simulator server.
if(TARGET sym_simulator_service AND TARGET sym_client)
  add_executable(bench_observer ${CMAKE_CURRENT_LIST_DIR}/bench_observer.cc)
  target_link_libraries(bench_observer PRIVATE sym_simulator_service sym_client absl::flags
    absl::flags_parse absl::strings)
  target_compile_definitions(bench_observer PRIVATE SYMBOLIZER_SHARED_DIR="${SYMBOLIZER_SHARED_DIR}")
endif()
