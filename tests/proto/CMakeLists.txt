if(NOT SYMBOLIZER_WITH_GRPC)
  return()
endif()
symbolizer_test(NAME proto_convert_test SRCS convert_test.cc DEPS sym_proto_convert LABELS unit)
