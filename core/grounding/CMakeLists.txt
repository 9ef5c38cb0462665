# The Grounder interface and the offline oracle backend; VLM providers live in vlm/.
add_library(sym_grounding grounder.cc)
target_link_libraries(sym_grounding PUBLIC sym_task)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vlm/CMakeLists.txt)
  add_subdirectory(vlm)
endif()
