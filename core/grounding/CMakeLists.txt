# The Grounder interface and the offline oracle backend; VLM providers live in vlm/.
add_library(sym_grounding grounder.cc oracle_grounder.cc grounder_factory.cc)
target_link_libraries(sym_grounding PUBLIC sym_task absl::flat_hash_set absl::strings)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vlm/CMakeLists.txt)
  add_subdirectory(vlm)
endif()
# The factory offers "vlm" only when the VLM backend was built (vlm/ is added above, after
# sym_grounding, so this link has to come last).
if(TARGET sym_vlm)
  target_link_libraries(sym_grounding PUBLIC sym_vlm)
  target_compile_definitions(sym_grounding PRIVATE HAVE_SYM_VLM=1)
endif()
