// UTF-8 validation: every text that becomes a protobuf `string` field (PDDL,
// goals, names) must be UTF-8, or the receiver cannot parse the message at all.
// Checked where text enters (files read by the CLI, converters) so the error
// names the text and the place of the first bad byte.
#ifndef SYMBOLIZER_CORE_UTIL_UTF8_H_
#define SYMBOLIZER_CORE_UTIL_UTF8_H_

#include <cstddef>
#include <cstdint>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace symbolizer {

// Byte offset of the first byte that does not start a well-formed UTF-8
// sequence (overlong forms, surrogates and code points above U+10FFFF
// included), or npos when `text` is UTF-8.
inline size_t FirstInvalidUtf8(absl::string_view text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const size_t n = text.size();
  size_t i = 0;
  while (i < n) {
    const unsigned char c = s[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    size_t len = 0;
    uint32_t cp = 0;
    uint32_t min = 0;
    if ((c & 0xE0) == 0xC0) {
      len = 2, cp = c & 0x1F, min = 0x80;
    } else if ((c & 0xF0) == 0xE0) {
      len = 3, cp = c & 0x0F, min = 0x800;
    } else if ((c & 0xF8) == 0xF0) {
      len = 4, cp = c & 0x07, min = 0x10000;
    } else {
      return i;
    }
    if (i + len > n) return i;
    for (size_t k = 1; k < len; ++k) {
      if ((s[i + k] & 0xC0) != 0x80) return i;
      cp = (cp << 6) | (s[i + k] & 0x3F);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return i;
    i += len;
  }
  return absl::string_view::npos;
}

// OK for UTF-8; else INVALID_ARGUMENT "<what> is not valid UTF-8 (line L, byte
// 0xNN at offset O)".
inline absl::Status CheckUtf8(absl::string_view text, absl::string_view what) {
  const size_t bad = FirstInvalidUtf8(text);
  if (bad == absl::string_view::npos) return absl::OkStatus();
  size_t line = 1;
  for (size_t i = 0; i < bad; ++i) line += text[i] == '\n';
  return absl::InvalidArgumentError(absl::StrCat(
      what, " is not valid UTF-8 (line ", line, ", byte 0x",
      absl::Hex(static_cast<unsigned char>(text[bad]), absl::kZeroPad2), " at offset ", bad, ")"));
}

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_UTIL_UTF8_H_
