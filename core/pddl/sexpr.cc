#include "core/pddl/sexpr.h"

#include <cctype>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace symbolizer::pddl {

absl::Status ErrorAt(absl::string_view source, Position pos, absl::string_view message) {
  return absl::InvalidArgumentError(
      absl::StrCat(source, ":", pos.line, ":", pos.col, ": ", message));
}

namespace {

bool IsNameChar(char c) {
  unsigned char u = static_cast<unsigned char>(c);
  if (std::isalnum(u)) return true;
  switch (c) {
    case '-':
    case '_':
    case '?':
    case ':':
    case '.':
    case '=':
    case '<':
    case '>':
    case '+':
    case '*':
    case '/':
    case '!':
    case '@':
    case '#':
    case '$':
    case '%':
    case '&':
    case '^':
    case '~':
    case '[':
    case ']':
    case '\'':
      return true;
    default:
      return false;
  }
}

class Reader {
 public:
  Reader(absl::string_view text, absl::string_view source) : text_(text), source_(source) {}

  absl::StatusOr<SExpr> ReadTop() {
    // Editors on Windows may start a file with a UTF-8 byte order mark.
    if (absl::StartsWith(text_, "\xEF\xBB\xBF")) i_ = 3;
    SkipSpace();
    if (AtEnd()) return ErrorAt(source_, pos_, "empty input: expected '(define ...)'");
    if (Peek() != '(') return ErrorAt(source_, pos_, "expected '('");
    SExpr top;
    absl::Status s = ReadList(top, 1);
    if (!s.ok()) return s;
    SkipSpace();
    if (!AtEnd()) return ErrorAt(source_, pos_, "unexpected text after the closing ')'");
    return top;
  }

 private:
  bool AtEnd() const { return i_ >= text_.size(); }
  char Peek() const { return text_[i_]; }
  // "\n", "\r\n" and a lone "\r" (old Mac files) each end a line.
  bool AtLineEnd() const { return Peek() == '\n' || Peek() == '\r'; }
  void Advance() {
    const bool crlf = text_[i_] == '\r' && i_ + 1 < text_.size() && text_[i_ + 1] == '\n';
    if ((text_[i_] == '\n' || text_[i_] == '\r') && !crlf) {
      ++pos_.line;
      pos_.col = 1;
    } else {
      ++pos_.col;
    }
    ++i_;
  }
  void SkipSpace() {
    while (!AtEnd()) {
      char c = Peek();
      if (c == ';') {
        while (!AtEnd() && !AtLineEnd()) Advance();
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        Advance();
      } else {
        break;
      }
    }
  }

  // At '(': reads up to and including the matching ')'.
  absl::Status ReadList(SExpr& out, int depth) {
    if (depth > kMaxNesting) return ErrorAt(source_, pos_, "expressions nested too deeply");
    out.is_list = true;
    out.pos = pos_;
    Advance();  // '('
    for (;;) {
      SkipSpace();
      if (AtEnd()) return ErrorAt(source_, out.pos, "unbalanced '(': missing ')'");
      char c = Peek();
      if (c == ')') {
        Advance();
        return absl::OkStatus();
      }
      SExpr item;
      if (c == '(') {
        absl::Status s = ReadList(item, depth + 1);
        if (!s.ok()) return s;
      } else if (IsNameChar(c)) {
        item.pos = pos_;
        while (!AtEnd() && IsNameChar(Peek())) {
          item.word.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(Peek()))));
          Advance();
        }
      } else {
        std::string shown = std::isprint(static_cast<unsigned char>(c))
                                ? std::string(1, c)
                                : absl::StrCat("\\x", absl::Hex(static_cast<unsigned char>(c)));
        return ErrorAt(source_, pos_, absl::StrCat("unexpected character '", shown, "'"));
      }
      out.items.push_back(std::move(item));
    }
  }

  absl::string_view text_;
  absl::string_view source_;
  size_t i_ = 0;
  Position pos_;
};

}  // namespace

absl::StatusOr<SExpr> ReadSExpr(absl::string_view text, absl::string_view source) {
  Reader reader(text, source);
  return reader.ReadTop();
}

}  // namespace symbolizer::pddl
