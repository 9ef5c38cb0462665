// Reading a small whole file (a key, a certificate, a token) with an error that says which
// file and what it was for.
#ifndef SYMBOLIZER_CORE_UTIL_READ_FILE_H_
#define SYMBOLIZER_CORE_UTIL_READ_FILE_H_

#include <fstream>
#include <sstream>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace symbolizer {

// The file's bytes; INVALID_ARGUMENT naming `what` (e.g. "TLS key") when the file cannot be
// read or holds only whitespace.
inline absl::StatusOr<std::string> ReadNonEmptyFile(const std::string& path,
                                                    absl::string_view what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::InvalidArgumentError(absl::StrCat("cannot read ", what, " file ", path));
  std::ostringstream text;
  text << in.rdbuf();
  std::string contents = text.str();
  if (absl::StripAsciiWhitespace(contents).empty()) {
    return absl::InvalidArgumentError(absl::StrCat(what, " file ", path, " is empty"));
  }
  return contents;
}

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_UTIL_READ_FILE_H_
