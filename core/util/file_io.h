// Whole-file reads and writes with errors that say which file and what it was for. The one place
// every binary and test reads its inputs (PDDL, images, plans, keys) and writes its outputs.
#ifndef SYMBOLIZER_CORE_UTIL_FILE_IO_H_
#define SYMBOLIZER_CORE_UTIL_FILE_IO_H_

#include <filesystem>
#include <fstream>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "core/util/utf8.h"

namespace symbolizer {

// "domain file 'x.pddl'", or "'x.pddl'" without `what`: how messages name a file.
inline std::string FileLabel(const std::string& path, absl::string_view what) {
  return what.empty() ? absl::StrCat("'", path, "'") : absl::StrCat(what, " file '", path, "'");
}

// Largest file ReadFile reads unless told otherwise: far above any PDDL file, image or plan the
// project reads, far below what would exhaust memory (`--problem /dev/zero` must fail cleanly).
inline constexpr size_t kMaxFileBytes = size_t{64} << 20;

// The file's bytes. NOT_FOUND when it cannot be opened, INVALID_ARGUMENT for a folder or a file
// longer than `max_bytes` (a device such as /dev/zero included), DATA_LOSS when reading fails
// part-way. `what` (e.g. "domain") names the file in the message.
inline absl::StatusOr<std::string> ReadFile(const std::string& path, absl::string_view what = "",
                                            size_t max_bytes = kMaxFileBytes) {
  const std::string name = FileLabel(path, what);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return absl::InvalidArgumentError(absl::StrCat(name, " is a folder, not a file"));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read ", name));
  // In chunks, never trusting the size the file system reports (pipes and devices have none).
  std::string bytes;
  char chunk[1 << 16];
  while (in) {
    in.read(chunk, sizeof chunk);
    const size_t got = static_cast<size_t>(in.gcount());
    if (bytes.size() + got > max_bytes) {
      return absl::InvalidArgumentError(
          absl::StrCat(name, " is larger than the limit of ", max_bytes, " bytes"));
    }
    bytes.append(chunk, got);
  }
  if (in.bad()) return absl::DataLossError(absl::StrCat("error while reading ", name));
  return bytes;
}

// A text file (PDDL, plans, prompts): ReadFile, then INVALID_ARGUMENT naming the file when it is
// empty or is not UTF-8 (protobuf string fields must be UTF-8).
inline absl::StatusOr<std::string> ReadTextFile(const std::string& path,
                                                absl::string_view what = "") {
  const std::string name = FileLabel(path, what);
  absl::StatusOr<std::string> text = ReadFile(path, what);
  if (!text.ok()) return text;
  if (text->empty()) return absl::InvalidArgumentError(absl::StrCat(name, " is empty"));
  if (absl::Status utf8 = CheckUtf8(*text, name); !utf8.ok()) return utf8;
  return text;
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

// Writes `bytes` to `path`, replacing the file. The folder must exist: an output path with a
// typo must not leave a tree of new folders behind (as root, anywhere). INVALID_ARGUMENT naming
// the path and the missing folder.
inline absl::Status WriteFile(const std::string& path, absl::string_view bytes) {
  const std::filesystem::path p(path);
  std::error_code ec;
  if (p.has_parent_path() && !std::filesystem::is_directory(p.parent_path(), ec)) {
    return absl::InvalidArgumentError(absl::StrCat("cannot write '", path, "': folder '",
                                                   p.parent_path().string(), "' does not exist"));
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) return absl::InvalidArgumentError(absl::StrCat("cannot write '", path, "'"));
  return absl::OkStatus();
}

// An output folder such as `--out DIR`: made when missing, as `mkdir` would (its parent must
// exist), so a mistyped path fails instead of growing a tree.
inline absl::Status MakeOutputFolder(const std::string& dir) {
  const std::filesystem::path p(dir);
  std::error_code ec;
  if (std::filesystem::is_directory(p, ec)) return absl::OkStatus();
  if (std::filesystem::exists(p, ec)) {
    return absl::InvalidArgumentError(absl::StrCat("output folder '", dir, "' is a file"));
  }
  const std::filesystem::path parent = p.has_parent_path() ? p.parent_path() : ".";
  if (!std::filesystem::is_directory(parent, ec)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "cannot make output folder '", dir, "': folder '", parent.string(), "' does not exist"));
  }
  if (!std::filesystem::create_directory(p, ec) && ec) {
    return absl::InvalidArgumentError(
        absl::StrCat("cannot make output folder '", dir, "': ", ec.message()));
  }
  return absl::OkStatus();
}

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_UTIL_FILE_IO_H_
