# bench_load: N concurrent Plan calls for T seconds against a running planner (--planner) or the
# three services started in this process (the CLI's embedded mode). Prints throughput, latency
# percentiles, errors by gRPC code and RSS at start, after warm-up and at the end.
if(TARGET sym_embedded)
  add_executable(bench_load ${CMAKE_CURRENT_LIST_DIR}/bench_load.cc)
  target_link_libraries(bench_load PRIVATE sym_embedded sym_client absl::flags
    absl::flags_parse absl::strings absl::synchronization)
  target_compile_definitions(bench_load PRIVATE SYMBOLIZER_SHARED_DIR="${SYMBOLIZER_SHARED_DIR}")
endif()
