#include "core/pddl/state_json.h"

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "core/pddl/writer.h"
#include "core/util/status_macros.h"

namespace symbolizer::pddl {

nlohmann::json StateToJson(const NamedState& state) {
  nlohmann::json objects = nlohmann::json::array();
  for (const Object& o : state.objects) objects.push_back({{"name", o.name}, {"type", o.type}});
  nlohmann::json atoms = nlohmann::json::array();
  for (const Atom& a : state.atoms) atoms.push_back(a.Positive().ToString());
  return nlohmann::json{{"objects", std::move(objects)}, {"atoms", std::move(atoms)}};
}

std::string StateToJsonText(const NamedState& state) { return StateToJson(state).dump(); }

absl::StatusOr<NamedState> StateFromJson(const nlohmann::json& j, const Vocabulary& vocabulary) {
  if (!j.is_object()) return absl::InvalidArgumentError("state JSON: expected an object");
  NamedState out;
  auto objects = j.find("objects");
  if (objects != j.end()) {
    if (!objects->is_array())
      return absl::InvalidArgumentError("state JSON: 'objects' must be an array");
    for (const nlohmann::json& o : *objects) {
      if (!o.is_object())
        return absl::InvalidArgumentError("state JSON: each object must be an object");
      auto name = o.find("name");
      if (name == o.end() || !name->is_string()) {
        return absl::InvalidArgumentError("state JSON: object without a string 'name'");
      }
      Object obj;
      obj.name = absl::AsciiStrToLower(name->get<std::string>());
      auto type = o.find("type");
      if (type != o.end()) {
        if (!type->is_string()) {
          return absl::InvalidArgumentError(
              absl::StrCat("state JSON: object '", obj.name, "' has a non-string 'type'"));
        }
        obj.type = absl::AsciiStrToLower(type->get<std::string>());
      }
      if (!IsPddlName(obj.name)) {
        return absl::InvalidArgumentError(
            absl::StrCat("state JSON: '", obj.name, "' is not a valid object name"));
      }
      if (!vocabulary.HasType(obj.type)) {
        return absl::InvalidArgumentError(
            absl::StrCat("state JSON: object '", obj.name, "' has unknown type '", obj.type, "'"));
      }
      for (const Object& seen : out.objects) {
        if (seen.name == obj.name) {
          return absl::InvalidArgumentError(
              absl::StrCat("state JSON: duplicate object '", obj.name, "'"));
        }
      }
      out.objects.push_back(std::move(obj));
    }
  }
  auto atoms = j.find("atoms");
  if (atoms != j.end()) {
    if (!atoms->is_array())
      return absl::InvalidArgumentError("state JSON: 'atoms' must be an array");
    for (const nlohmann::json& a : *atoms) {
      if (!a.is_string())
        return absl::InvalidArgumentError("state JSON: each atom must be a string");
      absl::StatusOr<Atom> atom = ParseAtom(a.get<std::string>());
      if (!atom.ok())
        return absl::InvalidArgumentError(absl::StrCat("state JSON: ", atom.status().message()));
      if (atom->negated) {
        return absl::InvalidArgumentError(
            absl::StrCat("state JSON: negated atom ", atom->ToString(), " in a state"));
      }
      if (absl::Status s = vocabulary.CheckAtom(*atom, out.objects); !s.ok()) {
        return absl::InvalidArgumentError(absl::StrCat("state JSON: ", s.message()));
      }
      out.atoms.push_back(*std::move(atom));
    }
  }
  return out;
}

absl::StatusOr<NamedState> StateFromJsonText(absl::string_view text, const Vocabulary& vocabulary) {
  nlohmann::json j = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded()) return absl::InvalidArgumentError("state JSON: not valid JSON");
  return StateFromJson(j, vocabulary);
}

}  // namespace symbolizer::pddl
