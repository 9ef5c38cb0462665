#include "core/task/vocabulary.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "core/task/type_hierarchy.h"
#include "core/util/status_macros.h"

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

ObjectTable::ObjectTable(const std::vector<Object>& objects, const std::vector<Object>& constants) {
  by_name_.reserve(objects.size() + constants.size());
  for (const Object& o : objects) by_name_.emplace(o.name, &o);
  for (const Object& o : constants) by_name_.emplace(o.name, &o);
}

const Object* ObjectTable::Find(absl::string_view name) const {
  auto it = by_name_.find(name);
  return it == by_name_.end() ? nullptr : it->second;
}

absl::Status Vocabulary::CheckAtom(const Atom& atom, const std::vector<Object>& objects) const {
  return CheckAtom(atom, ObjectTable(objects, constants));
}

absl::Status Vocabulary::CheckAtom(const Atom& atom, const ObjectTable& objects) const {
  const PredicateDef* pred = FindPredicate(atom.predicate);
  if (pred == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("unknown predicate '", atom.predicate, "' in ", atom.ToString()));
  }
  if (pred->params.size() != atom.args.size()) {
    return absl::InvalidArgumentError(absl::StrCat(atom.ToString(), ": predicate '", pred->name,
                                                   "' takes ", pred->params.size(),
                                                   " arguments, got ", atom.args.size()));
  }
  for (size_t i = 0; i < atom.args.size(); ++i) {
    const Object* found = objects.Find(atom.args[i]);
    if (found == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat(atom.ToString(), ": unknown object '", atom.args[i], "'"));
    }
    if (!IsSubtype(found->type, pred->params[i].type)) {
      return absl::InvalidArgumentError(absl::StrCat(atom.ToString(), ": argument ", i + 1, " '",
                                                     found->name, "' has type '", found->type,
                                                     "', expected '", pred->params[i].type, "'"));
    }
  }
  return absl::OkStatus();
}

namespace {

absl::Status Invalid(absl::string_view a, absl::string_view b = "", absl::string_view c = "") {
  return absl::InvalidArgumentError(absl::StrCat(a, b, c));
}

// Unique non-empty names, each entity in one place.
template <typename T, typename Name>
absl::Status CheckUnique(const std::vector<T>& items, absl::string_view what, Name name) {
  absl::flat_hash_map<absl::string_view, bool> seen;
  for (const T& item : items) {
    const std::string& n = name(item);
    if (n.empty()) return Invalid("a ", what, " has an empty name");
    if (!seen.emplace(n, true).second)
      return Invalid("duplicate ", what, absl::StrCat(" '", n, "'"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status Vocabulary::Validate() const {
  SYM_RETURN_IF_ERROR(
      CheckUnique(types, "type", [](const TypeDef& t) -> const std::string& { return t.name; }));
  absl::flat_hash_map<absl::string_view, const TypeDef*> by_name;
  for (const TypeDef& t : types) by_name.emplace(t.name, &t);
  for (const TypeDef& t : types) {
    for (const std::string& p : t.parents) {
      if (!HasType(p))
        return Invalid(absl::StrCat("type '", t.name, "' has an undeclared parent '", p, "'"));
    }
  }
  // A cycle: some type reaches itself going up (depth-first, three colours).
  absl::flat_hash_map<absl::string_view, int> colour;  // 1 on the path, 2 done
  for (const TypeDef& start : types) {
    std::vector<std::pair<const TypeDef*, size_t>> path{{&start, 0}};
    if (colour[start.name] == 2) continue;
    colour[start.name] = 1;
    while (!path.empty()) {
      auto& [t, next] = path.back();
      if (next == t->parents.size()) {
        colour[t->name] = 2;
        path.pop_back();
        continue;
      }
      const std::string& parent = t->parents[next++];
      auto it = by_name.find(parent);
      if (it == by_name.end()) continue;  // `object`
      int& c = colour[parent];
      if (c == 1) return Invalid(absl::StrCat("cyclic type hierarchy at '", parent, "'"));
      if (c == 0) {
        c = 1;
        path.emplace_back(it->second, 0);
      }
    }
  }
  auto check_params = [this](absl::string_view owner, const std::string& name,
                             const std::vector<Parameter>& params) -> absl::Status {
    absl::flat_hash_map<absl::string_view, bool> seen;
    for (const Parameter& p : params) {
      if (!seen.emplace(p.name, true).second) {
        return Invalid(
            absl::StrCat(owner, " '", name, "' has a duplicate parameter '", p.name, "'"));
      }
      if (!HasType(p.type)) {
        return Invalid(absl::StrCat(owner, " '", name, "': parameter '", p.name,
                                    "' has an unknown type '", p.type, "'"));
      }
    }
    return absl::OkStatus();
  };
  SYM_RETURN_IF_ERROR(CheckUnique(
      predicates, "predicate", [](const PredicateDef& d) -> const std::string& { return d.name; }));
  for (const PredicateDef& d : predicates)
    SYM_RETURN_IF_ERROR(check_params("predicate", d.name, d.params));
  SYM_RETURN_IF_ERROR(CheckUnique(actions, "action",
                                  [](const ActionDef& d) -> const std::string& { return d.name; }));
  for (const ActionDef& d : actions) SYM_RETURN_IF_ERROR(check_params("action", d.name, d.params));
  SYM_RETURN_IF_ERROR(CheckUnique(constants, "constant",
                                  [](const Object& o) -> const std::string& { return o.name; }));
  for (const Object& o : constants) {
    if (!HasType(o.type)) {
      return Invalid(absl::StrCat("constant '", o.name, "' has an unknown type '", o.type, "'"));
    }
  }
  return absl::OkStatus();
}

absl::Status Vocabulary::ValidateObjects(const std::vector<Object>& objects) const {
  absl::flat_hash_map<absl::string_view, const Object*> seen;
  for (const Object& c : constants) seen.emplace(c.name, &c);
  absl::flat_hash_map<absl::string_view, bool> own;
  for (const Object& o : objects) {
    if (o.name.empty()) return Invalid("an object has an empty name");
    if (!HasType(o.type)) {
      return Invalid(absl::StrCat("object '", o.name, "' has an unknown type '", o.type, "'"));
    }
    if (!own.emplace(o.name, true).second)
      return Invalid(absl::StrCat("duplicate object '", o.name, "'"));
    auto it = seen.find(o.name);
    if (it != seen.end() && it->second->type != o.type) {
      return Invalid(absl::StrCat("object '", o.name, "' redeclares a constant of type '",
                                  it->second->type, "' as '", o.type, "'"));
    }
  }
  return absl::OkStatus();
}

}  // namespace symbolizer
