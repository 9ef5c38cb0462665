// Command-line helpers shared by the service mains and the CLI (both parse absl flags).
#ifndef SYMBOLIZER_CORE_UTIL_COMMAND_LINE_H_
#define SYMBOLIZER_CORE_UTIL_COMMAND_LINE_H_

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/string_view.h"

namespace symbolizer {

// `args` with every occurrence of `--name VALUE` / `--name=VALUE` merged into one
// `--name=V1,V2,...` (first position kept), so a repeatable flag can be an absl list flag.
inline std::vector<std::string> MergeRepeatedFlag(std::vector<std::string> args,
                                                  absl::string_view name) {
  const std::string bare = absl::StrCat("--", name);
  const std::string with_eq = absl::StrCat(bare, "=");
  std::vector<std::string> values;
  std::vector<std::string> out;
  size_t first = std::string::npos;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--") {  // everything after is positional
      out.insert(out.end(), args.begin() + static_cast<long>(i), args.end());
      break;
    }
    std::string value;
    if (a == bare && i + 1 < args.size()) {
      value = args[++i];
    } else if (a.rfind(with_eq, 0) == 0) {
      value = a.substr(with_eq.size());
    } else {
      out.push_back(a);
      continue;
    }
    if (first == std::string::npos) {
      first = out.size();
      out.emplace_back();
    }
    if (!value.empty()) values.push_back(std::move(value));
  }
  if (first != std::string::npos) out[first] = absl::StrCat(with_eq, absl::StrJoin(values, ","));
  return out;
}

// argv-style pointers into `args` (which must outlive them).
inline std::vector<char*> ArgvOf(std::vector<std::string>& args) {
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  return argv;
}

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_UTIL_COMMAND_LINE_H_
