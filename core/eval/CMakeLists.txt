# Evaluation metrics over core value types (grounding F1 first; planning metrics may join).
add_library(sym_eval grounding_metrics.cc)
target_link_libraries(sym_eval PUBLIC sym_task nlohmann_json::nlohmann_json absl::strings
                      absl::str_format)
