// Small text helpers shared by the grounders and the evaluation harness.
#ifndef SYMBOLIZER_CORE_UTIL_TEXT_H_
#define SYMBOLIZER_CORE_UTIL_TEXT_H_

#include <string>

#include "absl/strings/ascii.h"
#include "absl/strings/string_view.h"

namespace symbolizer {

// Every run of ASCII whitespace as one space (leading and trailing runs included).
inline std::string CollapseWhitespace(absl::string_view text) {
  std::string out;
  for (char c : text) {
    if (!absl::ascii_isspace(static_cast<unsigned char>(c))) {
      out.push_back(c);
    } else if (out.empty() || out.back() != ' ') {
      out.push_back(' ');
    }
  }
  return out;
}

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_UTIL_TEXT_H_
