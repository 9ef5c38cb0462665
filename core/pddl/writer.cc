#include "core/pddl/writer.h"

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"

namespace symbolizer::pddl {

bool IsPddlName(absl::string_view name) {
  if (name.empty() || !absl::ascii_islower(static_cast<unsigned char>(name[0]))) return false;
  for (char c : name) {
    unsigned char u = static_cast<unsigned char>(c);
    if (!(absl::ascii_islower(u) || absl::ascii_isdigit(u) || c == '-' || c == '_')) return false;
  }
  return true;
}

std::string WriteProblem(absl::string_view domain_name, absl::string_view problem_name,
                         const std::vector<Object>& objects, const std::vector<Atom>& init,
                         const std::vector<Atom>& goal) {
  std::string out = absl::StrCat("(define (problem ", problem_name, ")\n  (:domain ", domain_name,
                                 ")\n  (:objects");
  for (size_t i = 0; i < objects.size(); ++i) {
    absl::StrAppend(&out, " ", objects[i].name);
    if (i + 1 == objects.size() || objects[i + 1].type != objects[i].type) {
      absl::StrAppend(&out, " - ", objects[i].type);
    }
  }
  absl::StrAppend(&out, ")\n  (:init");
  for (const Atom& a : init) {
    if (!a.negated) absl::StrAppend(&out, "\n    ", a.ToString());
  }
  absl::StrAppend(&out, ")\n  (:goal (and");
  for (const Atom& a : goal) absl::StrAppend(&out, "\n    ", a.ToString());
  absl::StrAppend(&out, ")))\n");
  return out;
}

}  // namespace symbolizer::pddl
