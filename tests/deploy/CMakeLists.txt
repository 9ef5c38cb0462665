# Deployment files (Dockerfile, compose, Kubernetes) checked against the real service binaries;
# the self-check proves that mutated files are caught.
if(TARGET symbolizer-planner AND TARGET symbolizer-grounder AND TARGET symbolizer-sim)
  foreach(mode check self_check)
    set(extra "")
    if(mode STREQUAL "self_check")
      set(extra --self-check)
    endif()
    add_test(NAME deploy_${mode}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_deploy.py
        --root ${PROJECT_SOURCE_DIR} --bin-dir $<TARGET_FILE_DIR:symbolizer-sim> ${extra})
    set_tests_properties(deploy_${mode} PROPERTIES LABELS "deploy" TIMEOUT 300)
  endforeach()
endif()
