# Evaluation harness tests (client/eval; not built without gRPC or without the worlds).
if(NOT TARGET sym_eval_harness)
  return()
endif()

symbolizer_test(NAME eval_prodg_test SRCS prodg_score_test.cc
  DEPS sym_eval_harness LABELS unit eval)
symbolizer_test(NAME eval_runner_test SRCS runner_test.cc
  DEPS sym_eval_harness LABELS unit eval)
if(TARGET symbolizer-eval)
  symbolizer_test(NAME eval_command_test SRCS eval_command_test.cc
    DEPS sym_eval_harness LABELS unit eval)
  add_dependencies(eval_command_test symbolizer-eval)
endif()
