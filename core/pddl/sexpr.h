// S-expression reader for PDDL text: the lexer (names lower-cased, `;` comments, 1-based
// line/column positions) and a bracket matcher producing a small tree that the domain and problem
// parsers interpret. Kept separate so every syntax error carries a position.
#ifndef SYMBOLIZER_CORE_PDDL_SEXPR_H_
#define SYMBOLIZER_CORE_PDDL_SEXPR_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace symbolizer::pddl {

// A position in the source text; line and column start at 1.
struct Position {
  int line = 1;
  int col = 1;
};

struct SExpr {
  bool is_list = false;
  std::string word;  // for non-lists, lower-cased
  std::vector<SExpr> items;
  Position pos;

  bool IsWord(absl::string_view w) const { return !is_list && word == w; }
  // True for a list whose first item is the word `head`.
  bool HeadIs(absl::string_view head) const {
    return is_list && !items.empty() && items[0].IsWord(head);
  }
};

// Nesting deeper than this is rejected (guards the recursive parsers' stack).
inline constexpr int kMaxNesting = 200;

// Reads exactly one top-level list from `text`. INVALID_ARGUMENT "<source>:<line>:<col>: ..."
// for unbalanced brackets, stray characters, trailing text or empty input.
absl::StatusOr<SExpr> ReadSExpr(absl::string_view text, absl::string_view source);

// "<source>:<line>:<col>: <message>" as INVALID_ARGUMENT.
absl::Status ErrorAt(absl::string_view source, Position pos, absl::string_view message);

}  // namespace symbolizer::pddl

#endif  // SYMBOLIZER_CORE_PDDL_SEXPR_H_
