#include "core/task/atom.h"

#include <cctype>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace symbolizer {
namespace {

std::string Call(const std::string& head, const std::vector<std::string>& args) {
  if (args.empty()) return absl::StrCat("(", head, ")");
  return absl::StrCat("(", head, " ", absl::StrJoin(args, " "), ")");
}

// Splits "(on a b)", "on(a, b)" or "on a b" into words, lower-cased.
absl::StatusOr<std::vector<std::string>> Words(absl::string_view text) {
  std::string t = absl::AsciiStrToLower(absl::StripAsciiWhitespace(text));
  for (char& c : t) {
    if (c == '(' || c == ')' || c == ',') c = ' ';
  }
  std::vector<std::string> words = absl::StrSplit(t, ' ', absl::SkipWhitespace());
  for (const std::string& w : words) {
    for (char c : w) {
      if (std::isspace(static_cast<unsigned char>(c))) continue;
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '?' ||
            c == '.' || c == '=')) {
        return absl::InvalidArgumentError(absl::StrCat("bad character in '", text, "'"));
      }
    }
  }
  if (words.empty()) return absl::InvalidArgumentError("empty atom or action");
  return words;
}

}  // namespace

std::string Atom::ToString() const {
  std::string positive = Call(predicate, args);
  return negated ? absl::StrCat("(not ", positive, ")") : positive;
}

std::string GroundAction::ToString() const { return Call(name, args); }

absl::StatusOr<Atom> ParseAtom(absl::string_view text) {
  auto words = Words(text);
  if (!words.ok()) return words.status();
  Atom atom;
  size_t first = 0;
  if ((*words)[0] == "not" && words->size() > 1) {
    atom.negated = true;
    first = 1;
  }
  atom.predicate = (*words)[first];
  atom.args.assign(words->begin() + first + 1, words->end());
  return atom;
}

absl::StatusOr<GroundAction> ParseGroundAction(absl::string_view text) {
  auto words = Words(text);
  if (!words.ok()) return words.status();
  GroundAction action;
  action.name = (*words)[0];
  action.args.assign(words->begin() + 1, words->end());
  return action;
}

}  // namespace symbolizer
