# Benchmarks: targets that print figures (tables and JSON). Not run by ctest.
file(GLOB bench_files ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${bench_files})
  include(${f})
endforeach()
