# bench_sim: successors/s per core of every registered world at several sizes, render time per
# image, and the 480x480 sprite draw / encode split. Prints a table and JSON.
if(TARGET sym_worlds AND TARGET sym_sprite_worlds)
  add_executable(bench_sim ${CMAKE_CURRENT_LIST_DIR}/bench_sim.cc)
  target_link_libraries(bench_sim PRIVATE sym_worlds sym_sprite_worlds sym_render
    nlohmann_json::nlohmann_json)
  if(TARGET sym_generators)
    target_link_libraries(bench_sim PRIVATE sym_generators)
    target_compile_definitions(bench_sim PRIVATE SYMBOLIZER_HAVE_GENERATORS=1)
  endif()
endif()
