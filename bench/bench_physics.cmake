# bench_physics: successors/s per core of the Bullet and kitchen worlds, render and encode time.
if(TARGET sym_bullet_worlds)
  add_executable(bench_physics ${CMAKE_CURRENT_LIST_DIR}/bench_physics.cc)
  target_link_libraries(bench_physics PRIVATE sym_bullet_worlds)
  if(TARGET sym_kitchen_world)
    target_link_libraries(bench_physics PRIVATE sym_kitchen_world)
    target_compile_definitions(bench_physics PRIVATE HAVE_SYM_KITCHEN_WORLD=1)
  endif()
endif()
