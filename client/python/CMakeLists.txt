# Python stubs for the example client, generated at build time with Debian's grpc_tools
# (/usr/bin/python3: `python3` on PATH may be another interpreter without python3-grpcio).
set(SYM_PYTHON "/usr/bin/python3")
set(out_dir ${PROJECT_BINARY_DIR}/client/python/gen)
set(SYM_PYTHON_STUBS_DIR ${out_dir} CACHE INTERNAL "generated Python stubs")
execute_process(COMMAND ${SYM_PYTHON} -c "import grpc_tools.protoc, grpc"
  RESULT_VARIABLE have_grpc_tools OUTPUT_QUIET ERROR_QUIET)
if(NOT have_grpc_tools EQUAL 0)
  message(STATUS "python3-grpc-tools not found: no Python stubs, no Python client test")
  return()
endif()
set(outputs "")
set(protos "")
foreach(name symbolizer/v1/common symbolizer/v1/simulator symbolizer/v1/grounding
        symbolizer/v1/planner symbolizer/v1/execution grpc_health/v1/health
        grpc_reflection/v1alpha/reflection)
  list(APPEND protos ${SYM_PROTO_ROOT}/${name}.proto)
  list(APPEND outputs ${out_dir}/${name}_pb2.py ${out_dir}/${name}_pb2_grpc.py)
endforeach()
add_custom_command(
  OUTPUT ${outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
  COMMAND ${SYM_PYTHON} -m grpc_tools.protoc --proto_path=${SYM_PROTO_ROOT}
    --python_out=${out_dir} --grpc_python_out=${out_dir} ${protos}
  DEPENDS ${protos}
  COMMENT "Python stubs for symbolizer.v1"
  VERBATIM)
add_custom_target(sym_python_stubs ALL DEPENDS ${outputs})
