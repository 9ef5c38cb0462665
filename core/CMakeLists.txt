# core/: transport-free domain and algorithms. No gRPC, no protobuf (checked by tests/lint).
add_library(sym_util INTERFACE)
target_link_libraries(sym_util INTERFACE absl::status absl::statusor absl::time absl::strings)

foreach(module task pddl search grounding planner execution eval)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
