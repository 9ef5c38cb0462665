#include "core/grounding/vlm/reply_parser.h"

#include <algorithm>
#include <cctype>
#include <set>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"

namespace symbolizer::vlm {
namespace {

using json = nlohmann::json;

// Non-strict servers sometimes wrap JSON in a Markdown fence.
absl::string_view StripFence(absl::string_view text) {
  text = absl::StripAsciiWhitespace(text);
  if (absl::ConsumePrefix(&text, "```")) {
    size_t newline = text.find('\n');
    text = newline == absl::string_view::npos ? "" : text.substr(newline + 1);
    absl::ConsumeSuffix(&text, "```");
  }
  return absl::StripAsciiWhitespace(text);
}

// An argument value: a string, or an object {"name": ...} (the reference's shape).
std::string ArgValue(const json& v) {
  if (v.is_string()) return NormalizeName(v.get<std::string>());
  if (v.is_object() && v.contains("name") && v["name"].is_string()) {
    return NormalizeName(v["name"].get<std::string>());
  }
  return "";
}

bool HasRepeat(const std::vector<std::string>& args) {
  std::set<std::string> seen(args.begin(), args.end());
  return seen.size() != args.size();
}

}  // namespace

absl::StatusOr<json> ParseReplyJson(absl::string_view text) {
  json root = json::parse(StripFence(text), nullptr, false);
  if (root.is_discarded()) {
    std::string head(text.substr(0, 80));
    return absl::InternalError(absl::StrCat("VLM reply is not valid JSON: '", head, "'"));
  }
  if (!root.is_object()) return absl::InternalError("VLM reply is not a JSON object");
  return root;
}

std::string NormalizeName(absl::string_view name) {
  std::string out = absl::AsciiStrToLower(absl::StripAsciiWhitespace(name));
  for (char& c : out) {
    if (c == ' ') c = '_';
  }
  if (out.empty() || !std::isalpha(static_cast<unsigned char>(out[0]))) return "";
  for (char c : out) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return "";
  }
  return out;
}

absl::StatusOr<ParsedObjects> ParseObjectsReply(absl::string_view text,
                                                const Vocabulary& vocabulary) {
  absl::StatusOr<json> root = ParseReplyJson(text);
  if (!root.ok()) return root.status();
  auto it = root->find("objects");
  if (it == root->end() || !it->is_array()) {
    return absl::InternalError("VLM reply has no 'objects' array");
  }
  ParsedObjects out;
  for (const json& item : *it) {
    if (!item.is_object() || !item.contains("name") || !item["name"].is_string() ||
        !item.contains("type") || !item["type"].is_string()) {
      out.diagnostics.push_back(
          absl::StrCat("dropped object item ", item.dump(), ": needs string 'name' and 'type'"));
      continue;
    }
    std::string raw = item["name"].get<std::string>();
    std::string name = NormalizeName(raw);
    std::string type = absl::AsciiStrToLower(item["type"].get<std::string>());
    if (name.empty()) {
      out.diagnostics.push_back(absl::StrCat("dropped object '", raw, "': not a PDDL name"));
      continue;
    }
    if (!vocabulary.HasType(type)) {
      out.diagnostics.push_back(
          absl::StrCat("dropped object '", name, "': unknown type '", type, "'"));
      continue;
    }
    auto same = [&](const Object& o) { return o.name == name; };
    if (std::any_of(vocabulary.constants.begin(), vocabulary.constants.end(), same)) {
      out.diagnostics.push_back(
          absl::StrCat("dropped object '", name, "': it is a domain constant"));
      continue;
    }
    auto dup = std::find_if(out.objects.begin(), out.objects.end(), same);
    if (dup != out.objects.end()) {
      out.diagnostics.push_back(absl::StrCat(
          "dropped duplicate object '", name, "'",
          dup->type == type ? "" : absl::StrCat(" (typed '", type, "', kept '", dup->type, "')")));
      continue;
    }
    out.objects.push_back(Object{name, type});
  }
  return out;
}

absl::StatusOr<ParsedAtoms> ParseAtomsReply(absl::string_view text, const Vocabulary& vocabulary,
                                            const std::vector<Object>& objects, bool literals) {
  absl::StatusOr<json> root = ParseReplyJson(text);
  if (!root.ok()) return root.status();
  ParsedAtoms out;
  std::set<Atom> seen;
  auto add = [&](Atom atom) {
    if (atom.args.size() > 1 && HasRepeat(atom.args)) {
      out.diagnostics.push_back(
          absl::StrCat("dropped ", atom.ToString(), ": names the same object twice"));
      return;
    }
    if (absl::Status s = vocabulary.CheckAtom(atom.Positive(), objects); !s.ok()) {
      out.diagnostics.push_back(absl::StrCat("dropped: ", s.message()));
      return;
    }
    if (!seen.insert(atom).second) {
      out.diagnostics.push_back(absl::StrCat("dropped duplicate ", atom.ToString()));
      return;
    }
    out.atoms.push_back(std::move(atom));
  };
  for (const auto& [key, value] : root->items()) {
    std::string predicate = absl::AsciiStrToLower(key);
    const PredicateDef* def = vocabulary.FindPredicate(predicate);
    if (def == nullptr) {
      out.diagnostics.push_back(absl::StrCat("dropped unknown predicate '", key, "'"));
      continue;
    }
    size_t arity = def->params.size();
    if (arity == 0 && !literals) {
      if (value.is_boolean()) {
        if (value.get<bool>()) add(Atom{predicate, {}, false});
      } else {
        out.diagnostics.push_back(absl::StrCat("dropped '", key, "': expected true or false"));
      }
      continue;
    }
    if (!value.is_array()) {
      out.diagnostics.push_back(absl::StrCat("dropped '", key, "': expected an array"));
      continue;
    }
    for (const json& item : value) {
      Atom atom{predicate, {}, false};
      bool ok = true;
      if (item.is_array()) {  // ["a", "b"]: accepted from unconstrained servers
        for (const json& v : item) atom.args.push_back(ArgValue(v));
      } else if (item.is_object()) {
        for (size_t i = 0; i < arity; ++i) {
          auto arg = item.find(absl::StrCat("a", i));
          if (arg == item.end()) {
            ok = false;
            break;
          }
          atom.args.push_back(ArgValue(*arg));
        }
        if (item.size() > arity + (item.contains("negated") ? 1 : 0)) ok = false;
        auto neg = item.find("negated");
        if (literals && neg != item.end() && neg->is_boolean()) atom.negated = neg->get<bool>();
      } else {
        ok = false;
      }
      if (!ok || atom.args.size() != arity) {
        out.diagnostics.push_back(absl::StrCat("dropped '", key, "' item ", item.dump(),
                                               ": predicate takes ", arity, " arguments"));
        continue;
      }
      add(std::move(atom));
    }
  }
  if (literals) {
    // p and (not p) together cannot both be goals.
    std::vector<Atom> kept;
    for (const Atom& a : out.atoms) {
      Atom opposite = a.Positive();
      opposite.negated = !a.negated;
      if (seen.count(opposite) > 0) {
        if (!a.negated) {
          out.diagnostics.push_back(absl::StrCat("dropped contradictory goal ", a.ToString(),
                                                 " and ", opposite.ToString()));
        }
        continue;
      }
      kept.push_back(a);
    }
    out.atoms = std::move(kept);
  }
  return out;
}

json ObjectsAnswer(const std::vector<Object>& objects) {
  json list = json::array();
  for (const Object& o : objects) list.push_back({{"name", o.name}, {"type", o.type}});
  return json{{"objects", list}};
}

json AtomsAnswer(const Vocabulary& vocabulary, const std::vector<std::string>& predicates,
                 const std::vector<Atom>& atoms, bool literals) {
  json answer = json::object();
  for (const std::string& name : predicates) {
    const PredicateDef* def = vocabulary.FindPredicate(name);
    if (def == nullptr) continue;
    bool boolean = def->params.empty() && !literals;
    json value = boolean ? json(false) : json::array();
    for (const Atom& a : atoms) {
      if (a.predicate != name || a.args.size() != def->params.size()) continue;
      if (boolean) {
        value = !a.negated;
        continue;
      }
      json item = json::object();
      for (size_t i = 0; i < a.args.size(); ++i) item[absl::StrCat("a", i)] = a.args[i];
      if (literals) item["negated"] = a.negated;
      value.push_back(item);
    }
    answer[name] = value;
  }
  return answer;
}

}  // namespace symbolizer::vlm
