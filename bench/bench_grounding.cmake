# bench_grounding: our own overhead per VLM grounding call (schema build, image preparation,
# request serialization, reply validation; no network). Prints a table and JSON.
if(TARGET sym_vlm)
  add_executable(bench_grounding ${CMAKE_CURRENT_LIST_DIR}/bench_grounding.cc)
  target_link_libraries(bench_grounding PRIVATE sym_vlm sym_pddl nlohmann_json::nlohmann_json)
  target_compile_definitions(bench_grounding PRIVATE SYMBOLIZER_SHARED_DIR="${SYMBOLIZER_SHARED_DIR}")
endif()
