#include "core/task/vocabulary.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "core/task/type_hierarchy.h"

namespace symbolizer {

bool IsSubtypeIn(const std::vector<TypeDef>& types, absl::string_view type,
                 absl::string_view ancestor) {
  if (ancestor == kRootType || type == ancestor) return true;
  // Walk up the hierarchy; the depth bound guards against cyclic declarations.
  std::vector<absl::string_view> frontier{type};
  for (size_t depth = 0; depth <= types.size() && !frontier.empty(); ++depth) {
    std::vector<absl::string_view> next;
    for (absl::string_view t : frontier) {
      for (const TypeDef& def : types) {
        if (def.name != t) continue;
        for (const std::string& p : def.parents) {
          if (p == ancestor) return true;
          next.push_back(p);
        }
      }
    }
    frontier = std::move(next);
  }
  return false;
}

bool Vocabulary::IsSubtype(absl::string_view type, absl::string_view ancestor) const {
  return IsSubtypeIn(types, type, ancestor);
}

std::vector<Object> Vocabulary::WithoutConstants(std::vector<Object> objects) const {
  std::vector<Object> out;
  for (Object& o : objects) {
    const bool constant = std::any_of(constants.begin(), constants.end(),
                                      [&](const Object& c) { return c.name == o.name; });
    if (!constant) out.push_back(std::move(o));
  }
  return out;
}

const PredicateDef* Vocabulary::FindPredicate(absl::string_view name) const {
  for (const PredicateDef& p : predicates) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

const ActionDef* Vocabulary::FindAction(absl::string_view name) const {
  for (const ActionDef& a : actions) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

bool Vocabulary::HasType(absl::string_view name) const {
  if (name == kRootType) return true;
  return std::any_of(types.begin(), types.end(), [&](const TypeDef& t) { return t.name == name; });
}

std::vector<std::string> Vocabulary::TypeNames() const {
  std::vector<std::string> names{std::string(kRootType)};
  for (const TypeDef& t : types) {
    if (t.name != kRootType) names.push_back(t.name);
  }
  return names;
}

absl::Status Vocabulary::CheckAtom(const Atom& atom, const std::vector<Object>& objects) const {
  const PredicateDef* pred = FindPredicate(atom.predicate);
  if (pred == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat("unknown predicate '", atom.predicate, "' in ",
                                                   atom.ToString()));
  }
  if (pred->params.size() != atom.args.size()) {
    return absl::InvalidArgumentError(absl::StrCat(atom.ToString(), ": predicate '", pred->name,
                                                   "' takes ", pred->params.size(),
                                                   " arguments, got ", atom.args.size()));
  }
  for (size_t i = 0; i < atom.args.size(); ++i) {
    const Object* found = nullptr;
    for (const Object& o : objects) {
      if (o.name == atom.args[i]) found = &o;
    }
    for (const Object& o : constants) {
      if (found == nullptr && o.name == atom.args[i]) found = &o;
    }
    if (found == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat(atom.ToString(), ": unknown object '", atom.args[i], "'"));
    }
    if (!IsSubtype(found->type, pred->params[i].type)) {
      return absl::InvalidArgumentError(absl::StrCat(
          atom.ToString(), ": argument ", i + 1, " '", found->name, "' has type '", found->type,
          "', expected '", pred->params[i].type, "'"));
    }
  }
  return absl::OkStatus();
}

}  // namespace symbolizer
