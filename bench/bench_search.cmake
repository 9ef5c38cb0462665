# bench_search: every search engine x instance (PDDLGym problems, generated Blocks and Hanoi),
# in-process and (--remote, with gRPC) through a loopback simulator service; prints a table and
# JSON.
if(TARGET sym_search AND TARGET sym_pddl_world AND TARGET sym_generators)
  add_executable(bench_search ${CMAKE_CURRENT_LIST_DIR}/bench_search.cc)
  target_link_libraries(bench_search PRIVATE sym_search sym_generators sym_pddl_world
    nlohmann_json::nlohmann_json)
  target_compile_definitions(bench_search PRIVATE SYMBOLIZER_SHARED_DIR="${SYMBOLIZER_SHARED_DIR}")
  if(TARGET sym_embedded)
    target_link_libraries(bench_search PRIVATE sym_embedded sym_client)
    target_compile_definitions(bench_search PRIVATE SYMBOLIZER_BENCH_REMOTE)
  endif()
endif()
