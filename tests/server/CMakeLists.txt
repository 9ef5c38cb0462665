if(NOT SYMBOLIZER_WITH_GRPC)
  return()
endif()
symbolizer_test(NAME server_common_test SRCS server_common_test.cc
  DEPS sym_server_common sym_cli_flags LABELS unit)
