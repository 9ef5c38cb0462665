# Closed-loop execution through the public RPC on loopback.
if(NOT SYMBOLIZER_WITH_GRPC)
  return()
endif()

symbolizer_test(NAME execution_service_test SRCS execution_service_test.cc
  DEPS sym_embedded sym_execution_service sym_client sym_worlds LABELS integration TIMEOUT 300)
