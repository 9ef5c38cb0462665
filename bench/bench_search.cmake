# bench_search: every search engine x instance (PDDLGym problems, generated Blocks and Hanoi),
# in-process; prints a table and JSON.
if(TARGET sym_search AND TARGET sym_pddl_world AND TARGET sym_generators)
  add_executable(bench_search ${CMAKE_CURRENT_LIST_DIR}/bench_search.cc)
  target_link_libraries(bench_search PRIVATE sym_search sym_generators sym_pddl_world
    nlohmann_json::nlohmann_json)
  target_compile_definitions(bench_search PRIVATE SYMBOLIZER_SHARED_DIR="${SYMBOLIZER_SHARED_DIR}")
endif()
