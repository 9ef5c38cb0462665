// Whole-file reads and writes with errors that say which file and what it was for. The one place
// every binary and test reads its inputs (PDDL, images, plans, keys) and writes its outputs.
#ifndef SYMBOLIZER_CORE_UTIL_FILE_IO_H_
#define SYMBOLIZER_CORE_UTIL_FILE_IO_H_

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace symbolizer {

// The file's bytes. NOT_FOUND when it cannot be opened, INVALID_ARGUMENT for a folder, DATA_LOSS
// when reading fails part-way. `what` (e.g. "domain") names the file in the message.
inline absl::StatusOr<std::string> ReadFile(const std::string& path, absl::string_view what = "") {
  const std::string name = what.empty() ? absl::StrCat("'", path, "'")
                                        : absl::StrCat(what, " file '", path, "'");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return absl::InvalidArgumentError(absl::StrCat(name, " is a folder, not a file"));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read ", name));
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) return absl::DataLossError(absl::StrCat("error while reading ", name));
  return bytes.str();
}

// For configuration files (keys, certificates, tokens): INVALID_ARGUMENT when the file cannot be
// read or holds only whitespace, since either is a bad setting.
inline absl::StatusOr<std::string> ReadNonEmptyFile(const std::string& path,
                                                    absl::string_view what) {
  absl::StatusOr<std::string> contents = ReadFile(path, what);
  if (!contents.ok()) return absl::InvalidArgumentError(contents.status().message());
  if (absl::StripAsciiWhitespace(*contents).empty()) {
    return absl::InvalidArgumentError(absl::StrCat(what, " file '", path, "' is empty"));
  }
  return contents;
}

// Writes `bytes` to `path`, creating its folder; INVALID_ARGUMENT when that is not possible.
inline absl::Status WriteFile(const std::string& path, absl::string_view bytes) {
  const std::filesystem::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (ec || !out) return absl::InvalidArgumentError(absl::StrCat("cannot write '", path, "'"));
  return absl::OkStatus();
}

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_UTIL_FILE_IO_H_
