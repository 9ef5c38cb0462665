// Status propagation macros. Debian 12's abseil (20220623) predates absl's own
// status_macros.h, so the project keeps these two, and only these two.
#ifndef SYMBOLIZER_CORE_UTIL_STATUS_MACROS_H_
#define SYMBOLIZER_CORE_UTIL_STATUS_MACROS_H_

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define SYM_CONCAT_INNER_(a, b) a##b
#define SYM_CONCAT_(a, b) SYM_CONCAT_INNER_(a, b)

// Returns from the enclosing function when `expr` (an absl::Status) is not OK.
#define SYM_RETURN_IF_ERROR(expr)                               \
  do {                                                          \
    if (absl::Status sym_status_ = (expr); !sym_status_.ok()) { \
      return sym_status_;                                       \
    }                                                           \
  } while (false)

// `lhs = value of expr` (an absl::StatusOr<T>), or returns its error.
#define SYM_ASSIGN_OR_RETURN(lhs, expr) \
  SYM_ASSIGN_OR_RETURN_IMPL_(SYM_CONCAT_(sym_statusor_, __LINE__), lhs, expr)
#define SYM_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                               \
  if (!tmp.ok()) return std::move(tmp).status();   \
  lhs = std::move(tmp).value()

#endif  // SYMBOLIZER_CORE_UTIL_STATUS_MACROS_H_
