# GoogleTest suites, one folder per area, each registered with ctest and labelled.
file(GLOB areas LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT areas)
# testing/ (shared test helpers) first, so every other area can link them.
list(REMOVE_ITEM areas testing)
list(PREPEND areas testing)
foreach(area ${areas})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
