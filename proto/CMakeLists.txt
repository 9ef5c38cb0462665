# Wire contracts (symbolizer.v1): C++ messages, gRPC stubs (with mocks) and core <-> proto
# converters. protoc runs through add_custom_command because CMake 3.25's protobuf_generate has
# no PLUGIN_OPTIONS (needed for generate_mock_code=true).
if(NOT SYMBOLIZER_WITH_GRPC)
  return()
endif()

set(SYM_PROTO_NAMES symbolizer/v1/common symbolizer/v1/simulator symbolizer/v1/grounding
  symbolizer/v1/planner symbolizer/v1/execution grpc_health/v1/health)
set(SYM_PROTO_SRC_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(SYM_PROTO_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
# The proto sources, for other folders (client/python generates Python stubs from them).
set(SYM_PROTO_FILES "" CACHE INTERNAL "symbolizer.v1 .proto files")
set(SYM_PROTO_ROOT ${SYM_PROTO_SRC_DIR} CACHE INTERNAL "include root of the .proto files")

get_target_property(SYM_GRPC_CPP_PLUGIN gRPC::grpc_cpp_plugin LOCATION)
set(msg_srcs "")
set(grpc_srcs "")
set(proto_files "")
foreach(name ${SYM_PROTO_NAMES})
  set(src ${SYM_PROTO_SRC_DIR}/${name}.proto)
  set(out ${SYM_PROTO_OUT_DIR}/${name})
  list(APPEND proto_files ${src})
  add_custom_command(
    OUTPUT ${out}.pb.cc ${out}.pb.h ${out}.grpc.pb.cc ${out}.grpc.pb.h ${out}_mock.grpc.pb.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${SYM_PROTO_OUT_DIR}
    COMMAND protobuf::protoc
      --proto_path=${SYM_PROTO_SRC_DIR}
      --cpp_out=${SYM_PROTO_OUT_DIR}
      --grpc_out=generate_mock_code=true:${SYM_PROTO_OUT_DIR}
      --plugin=protoc-gen-grpc=${SYM_GRPC_CPP_PLUGIN}
      ${src}
    DEPENDS ${src} protobuf::protoc
    COMMENT "protoc ${name}.proto"
    VERBATIM)
  if(name MATCHES "^grpc_health")
    set(health_srcs ${out}.pb.cc ${out}.grpc.pb.cc)
  else()
    list(APPEND msg_srcs ${out}.pb.cc)
    list(APPEND grpc_srcs ${out}.grpc.pb.cc)
  endif()
endforeach()
set(SYM_PROTO_FILES ${proto_files} CACHE INTERNAL "symbolizer.v1 .proto files")

# Messages only (libprotobuf): what proto/convert and non-gRPC tools may link.
add_library(sym_proto_msgs ${msg_srcs})
target_include_directories(sym_proto_msgs PUBLIC ${SYM_PROTO_OUT_DIR})
target_link_libraries(sym_proto_msgs PUBLIC protobuf::libprotobuf)
# Protobuf's generated code is not -Wextra clean on every compiler.
target_compile_options(sym_proto_msgs PRIVATE -Wno-unused-parameter)

# Messages + gRPC service stubs (and gmock stubs in *_mock.grpc.pb.h).
add_library(sym_proto ${grpc_srcs})
target_link_libraries(sym_proto PUBLIC sym_proto_msgs gRPC::grpc++)
target_compile_options(sym_proto PRIVATE -Wno-unused-parameter)

# Client stubs of the standard health service (servers use gRPC's built-in implementation).
add_library(sym_health_proto ${health_srcs})
target_include_directories(sym_health_proto PUBLIC ${SYM_PROTO_OUT_DIR})
target_link_libraries(sym_health_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
target_compile_options(sym_health_proto PRIVATE -Wno-unused-parameter)

# core <-> proto value converters. Never links grpc++.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
add_library(sym_proto_convert convert/convert.cc)
target_link_libraries(sym_proto_convert PUBLIC sym_proto_msgs sym_task absl::time absl::span
  PRIVATE OpenSSL::Crypto)

# ExecutionService and Validate converters (core/execution <-> proto).
if(TARGET sym_execution)
  add_library(sym_execution_convert convert/execution_convert.cc)
  target_link_libraries(sym_execution_convert PUBLIC sym_proto_convert sym_execution)
endif()
