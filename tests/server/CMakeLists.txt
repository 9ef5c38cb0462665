if(NOT SYMBOLIZER_WITH_GRPC)
  return()
endif()
symbolizer_test(NAME server_common_test SRCS server_common_test.cc
  DEPS sym_server_common sym_cli_flags LABELS unit)

# Throw-away TLS material for the security tests, made at test time with the openssl command.
find_program(OPENSSL_COMMAND openssl)
if(OPENSSL_COMMAND)
  set(tls_dir ${CMAKE_CURRENT_BINARY_DIR}/tls)
  add_test(NAME server_tls_certs
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_test_certs.sh ${tls_dir})
  set_tests_properties(server_tls_certs PROPERTIES FIXTURES_SETUP tls_certs LABELS unit)
  symbolizer_test(NAME server_security_test SRCS security_test.cc
    DEPS sym_simulator_service sym_client sym_health_proto LABELS unit)
  target_compile_definitions(server_security_test PRIVATE SYMBOLIZER_TLS_DIR="${tls_dir}")
  set_tests_properties(server_security_test PROPERTIES FIXTURES_REQUIRED tls_certs)
endif()

symbolizer_test(NAME server_observability_test SRCS observability_test.cc
  DEPS sym_simulator_service sym_grounding_service sym_planner_service sym_client sym_grounders LABELS unit)

# The grounder's VLM counters over a loopback fake VLM (the grounding tests' HTTP server).
if(TARGET sym_fake_vlm_server)
  symbolizer_test(NAME server_grounder_metrics_test SRCS grounder_metrics_test.cc
    DEPS sym_grounding_service sym_client sym_fake_vlm_server sym_pddl sym_grounders LABELS unit)
endif()

# Issue 14: limits, statuses the client receives, metric label bound, validation, shutdown.
symbolizer_test(NAME server_hardening_test SRCS hardening_test.cc
  DEPS sym_simulator_service sym_grounding_service sym_client LABELS unit)
