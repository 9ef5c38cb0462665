# bench_rpc: batched Expand over loopback gRPC vs in-process successors/s, and Plan latency
# through the three embedded services. Prints a table.
if(TARGET sym_embedded)
  add_executable(bench_rpc ${CMAKE_CURRENT_LIST_DIR}/bench_rpc.cc)
  target_link_libraries(bench_rpc PRIVATE sym_embedded sym_client absl::strings)
  target_compile_definitions(bench_rpc PRIVATE SYMBOLIZER_SHARED_DIR="${SYMBOLIZER_SHARED_DIR}")
endif()
