# Fuzz targets (issue 14), one per decoder of untrusted input. With clang and
# -DSYMBOLIZER_FUZZ=ON (scripts/fuzz.sh) each is a libFuzzer binary; in the regular build each is
# linked with replay_main.cc instead and ctest replays the seed corpora from ../shared/data and
# every crash found so far (regressions/<target>/) through it: the CI regression pass.
set(data ${SYMBOLIZER_SHARED_DIR}/data)
set(fuzz_pddl_deps sym_pddl)
set(fuzz_pddl_seeds ${data}/pddlgym/blocks ${data}/prodg ${data}/viplan/blocksworld/problems
  ${data}/vilain_gpt4_outputs)
set(fuzz_state_json_deps sym_pddl)
set(fuzz_state_json_seeds ${data}/vilain_gpt4_outputs ${CMAKE_CURRENT_SOURCE_DIR}/seeds/state_json)
set(fuzz_vlm_reply_deps sym_vlm)
set(fuzz_vlm_reply_seeds ${CMAKE_CURRENT_SOURCE_DIR}/seeds/vlm_reply)
set(fuzz_image_deps sym_vlm)
set(fuzz_image_seeds ${data}/prodg/blocksworld ${data}/viplan/blocksworld/rendering)
set(fuzz_proto_deps sym_proto_convert)
set(fuzz_proto_seeds ${CMAKE_CURRENT_SOURCE_DIR}/seeds/proto)

foreach(name pddl state_json vlm_reply image proto)
  set(target fuzz_${name})
  if(NOT TARGET ${${target}_deps})
    continue()
  endif()
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE ${${target}_deps})
  if(SYMBOLIZER_FUZZ)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${target} PRIVATE replay_main.cc)
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    add_test(NAME ${target}_replay COMMAND ${target} --max_files 150
      ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name} ${${target}_seeds})
    set_tests_properties(${target}_replay PROPERTIES TIMEOUT 120 LABELS fuzz)
  endif()
endforeach()
