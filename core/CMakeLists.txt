# core/: transport-free domain and algorithms. No gRPC, no protobuf (checked by tests/lint).
add_library(sym_util INTERFACE)
# core/util/build_info.h: version, build type and source revision, for --version and metrics.
execute_process(COMMAND git describe --always --dirty WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE SYMBOLIZER_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT SYMBOLIZER_GIT_REVISION)
  set(SYMBOLIZER_GIT_REVISION unknown)
endif()
configure_file(util/build_info.h.in ${PROJECT_BINARY_DIR}/core/util/build_info.h @ONLY)
target_link_libraries(sym_util INTERFACE absl::status absl::statusor absl::time absl::strings)

foreach(module registry image task pddl search grounding planner execution eval)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
