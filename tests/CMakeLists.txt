# GoogleTest suites, one folder per area, each registered with ctest and labelled.
foreach(area testing lint task pddl search planner grounding sim proto server integration deploy eval clients)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
