# sim/: worlds. Depends on core only (plus Bullet and OpenCV); never on protobuf or gRPC.
# Built-in PDDL (sim/data/: the worlds' domains and example problems, one copy of each),
# embedded so the binaries read no data files at run time.
file(GLOB_RECURSE sim_data_files CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/data
     ${CMAKE_CURRENT_SOURCE_DIR}/data/*.pddl)
symbolizer_embed_files(TARGET sym_sim_data NAMESPACE symbolizer::sim::data BASE_DIR data
                       FILES ${sim_data_files})
foreach(module world render pddl sprite render3d bullet kitchen viplan generators)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/simulator.cc)
  # Every world this build has, and the in-process simulator over them.
  add_library(sym_worlds worlds.cc simulator.cc)
  target_link_libraries(sym_worlds PUBLIC sym_world)
  foreach(lib sym_pddl_world sym_sprite_worlds sym_bullet_worlds sym_kitchen_world sym_viplan_worlds)
    if(TARGET ${lib})
      target_link_libraries(sym_worlds PUBLIC ${lib})
      string(TOUPPER ${lib} flag)
      target_compile_definitions(sym_worlds PRIVATE HAVE_${flag}=1)
    endif()
  endforeach()
endif()
