# Evaluation harness tests (client/eval; not built without gRPC or without the worlds).
if(NOT TARGET sym_eval_harness)
  return()
endif()

symbolizer_test(NAME eval_prodg_test SRCS prodg_score_test.cc
  DEPS sym_eval_harness LABELS unit eval)
symbolizer_test(NAME eval_runner_test SRCS runner_test.cc
  DEPS sym_eval_harness LABELS unit eval)
if(TARGET sym_vlm)
  # Grounding F1 and the Table 5 baselines over a real HTTP VLM fake.
  symbolizer_test(NAME eval_grounding_test SRCS grounding_eval_test.cc
    DEPS sym_eval_harness sym_fake_vlm_server LABELS unit eval)
  symbolizer_test(NAME eval_baselines_test SRCS baselines_test.cc
    DEPS sym_eval_harness sym_fake_vlm_server LABELS unit eval)
endif()
if(TARGET symbolizer-eval)
  symbolizer_test(NAME eval_command_test SRCS eval_command_test.cc
    DEPS sym_eval_harness sym_fake_vlm_server LABELS unit eval)
  add_dependencies(eval_command_test symbolizer-eval)
endif()
