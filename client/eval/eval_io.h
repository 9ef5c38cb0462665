// Small file helpers for the evaluation harness (reading data files, writing reports), so the
// harness library needs no CLI or transport code.
#ifndef SYMBOLIZER_CLIENT_EVAL_EVAL_IO_H_
#define SYMBOLIZER_CLIENT_EVAL_EVAL_IO_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace symbolizer::eval {

// The whole file; NOT_FOUND naming the path when it cannot be opened.
absl::StatusOr<std::string> ReadTextFile(const std::string& path);
// Writes (replaces) `path`, creating its parent folders. INTERNAL naming the path on failure.
absl::Status WriteTextFile(const std::string& path, absl::string_view text);
// `path` when absolute, else `base_dir`/`path`.
std::string ResolvePath(const std::string& base_dir, const std::string& path);

}  // namespace symbolizer::eval

#endif  // SYMBOLIZER_CLIENT_EVAL_EVAL_IO_H_
