# Layering lint: forbidden includes per layer (see check_layering.py), plus a self-check that
# proves each rule can fail.
add_test(NAME lint_layering
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py ${PROJECT_SOURCE_DIR})
add_test(NAME lint_layering_self_check
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py --self-check)
set_tests_properties(lint_layering lint_layering_self_check PROPERTIES LABELS "lint" TIMEOUT 60)
# Format lint: every C++ file follows .clang-format (clang-format 14), plus its self-check.
add_test(NAME lint_format
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_format.py ${PROJECT_SOURCE_DIR})
add_test(NAME lint_format_self_check
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_format.py --self-check)
set_tests_properties(lint_format lint_format_self_check PROPERTIES LABELS "lint" TIMEOUT 120)
