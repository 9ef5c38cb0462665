#include "core/grounding/vlm/schema.h"

#include <algorithm>
#include <cctype>
#include <limits>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace symbolizer::vlm {
namespace {

bool Inline(Dialect d) {
  return d == Dialect::kLlamaCpp || d == Dialect::kOllama || d == Dialect::kMistral ||
         d == Dialect::kGeminiOpenApi;
}
bool IsGemini(Dialect d) { return d == Dialect::kGeminiJson || d == Dialect::kGeminiOpenApi; }

// OpenAPI's Schema uses upper-case type names in Google's REST examples.
std::string TypeName(Dialect d, absl::string_view type) {
  if (d != Dialect::kGeminiOpenApi) return std::string(type);
  std::string upper(type);
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return upper;
}

json Leaf(Dialect d, absl::string_view type) { return json{{"type", TypeName(d, type)}}; }

json StringEnum(Dialect d, const std::vector<std::string>& values) {
  json node = Leaf(d, "string");
  node["enum"] = values;
  return node;
}

// An object node with every property required, closed where the dialect has the keyword.
json ObjectNode(Dialect d, const std::vector<std::pair<std::string, json>>& props) {
  json node = Leaf(d, "object");
  json properties = json::object();
  json required = json::array();
  for (const auto& [key, value] : props) {
    properties[key] = value;
    required.push_back(key);
  }
  node["properties"] = std::move(properties);
  node["required"] = required;
  if (d != Dialect::kGeminiOpenApi) node["additionalProperties"] = false;
  // Gemini 2.0 needs an explicit order; later models follow key order (VLM_APIS.md §1.2).
  if (IsGemini(d)) node["propertyOrdering"] = required;
  return node;
}

json ArrayOf(Dialect d, json items) {
  json node = Leaf(d, "array");
  node["items"] = std::move(items);
  return node;
}

std::vector<std::string> Candidates(const Vocabulary& v, const std::vector<Object>& objects,
                                    const std::string& type) {
  std::vector<std::string> names;
  auto add = [&](const Object& o) {
    if (v.IsSubtype(o.type, type) && std::find(names.begin(), names.end(), o.name) == names.end()) {
      names.push_back(o.name);
    }
  };
  for (const Object& o : objects) add(o);
  for (const Object& o : v.constants) add(o);
  return names;
}

std::string Signature(const PredicateDef& p) {
  std::vector<std::string> parts{p.name};
  for (const Parameter& param : p.params) {
    parts.push_back(absl::StrCat(param.name, " - ", param.type));
  }
  return absl::StrCat("(", absl::StrJoin(parts, " "), ")");
}

struct Walker {
  const json& root;
  SchemaSize size;

  void Walk(const json& node, int depth, int refs) {
    if (!node.is_object()) return;
    size.depth = std::max(size.depth, depth);
    auto ref = node.find("$ref");
    if (ref != node.end() && ref->is_string()) {
      absl::string_view path = ref->get_ref<const std::string&>();
      constexpr absl::string_view kPrefix = "#/$defs/";
      auto defs = root.find("$defs");
      if (refs < 32 && absl::StartsWith(path, kPrefix) && defs != root.end() && defs->is_object()) {
        auto target = defs->find(std::string(path.substr(kPrefix.size())));
        if (target != defs->end()) Walk(*target, depth, refs + 1);
      }
      return;
    }
    auto e = node.find("enum");
    if (e != node.end() && e->is_array()) {
      size_t chars = 0;
      for (const json& value : *e) {
        if (value.is_string()) chars += value.get_ref<const std::string&>().size();
      }
      size.enum_values += static_cast<int>(e->size());
      size.string_chars += chars;
      if (static_cast<int>(e->size()) > size.largest_enum) {
        size.largest_enum = static_cast<int>(e->size());
        size.largest_enum_chars = chars;
      }
    }
    auto props = node.find("properties");
    if (props != node.end() && props->is_object()) {
      for (const auto& [key, value] : props->items()) {
        ++size.properties;
        size.string_chars += key.size();
        Walk(value, depth + 1, refs);
      }
    }
    auto items = node.find("items");
    if (items != node.end()) Walk(*items, depth + 1, refs);
    for (const char* key : {"anyOf", "oneOf"}) {
      auto branches = node.find(key);
      if (branches != node.end() && branches->is_array()) {
        for (const json& b : *branches) Walk(b, depth, refs);
      }
    }
  }
};

}  // namespace

absl::string_view DialectName(Dialect dialect) {
  switch (dialect) {
    case Dialect::kOpenAiStrict:
      return "openai";
    case Dialect::kVllm:
      return "vllm";
    case Dialect::kLlamaCpp:
      return "llamacpp";
    case Dialect::kOllama:
      return "ollama";
    case Dialect::kMistral:
      return "mistral";
    case Dialect::kGeminiJson:
      return "gemini";
    case Dialect::kGeminiOpenApi:
      return "gemini-openapi";
  }
  return "unknown";
}

SchemaSize MeasureSchema(const json& schema) {
  Walker walker{schema, {}};
  walker.Walk(schema, 1, 0);
  walker.size.bytes = schema.dump().size();
  return walker.size;
}

SchemaLimits LimitsFor(Dialect dialect) {
  constexpr int kMany = std::numeric_limits<int>::max();
  constexpr size_t kLots = std::numeric_limits<size_t>::max();
  switch (dialect) {
    case Dialect::kOpenAiStrict:
      // Published (VLM_APIS.md §2.2).
      return {size_t{1} << 20, 1000, 5000, 10, 120000, 250, 15000};
    case Dialect::kVllm:
      // llguidance handles ~4 MB; grammar compile time grows with size, so stay well below.
      return {size_t{1} << 20, kMany, kMany, 64, kLots, kMany, kLots};
    case Dialect::kLlamaCpp:
    case Dialect::kOllama:
      // Ollama's grammar buffer is <= 1 MiB at ~4x the schema length.
      return {size_t{256} << 10, kMany, kMany, 64, kLots, kMany, kLots};
    case Dialect::kMistral:
      // Mistral pastes the schema into the system prompt: keep it small.
      return {size_t{64} << 10, 1000, 5000, 10, 120000, 250, 15000};
    case Dialect::kGeminiJson:
    case Dialect::kGeminiOpenApi:
      // None published; community reports fail at ~100-260 values in one enum (VLM_APIS.md §1.3).
      return {size_t{128} << 10, 500, 2000, 10, 16000, 90, 0};
  }
  return {};
}

std::string ExceededLimits(const SchemaSize& s, const SchemaLimits& l) {
  std::vector<std::string> over;
  if (s.bytes > l.max_bytes) over.push_back(absl::StrCat("bytes ", s.bytes, " > ", l.max_bytes));
  if (s.enum_values > l.max_enum_values) {
    over.push_back(absl::StrCat("enum values ", s.enum_values, " > ", l.max_enum_values));
  }
  if (s.properties > l.max_properties) {
    over.push_back(absl::StrCat("properties ", s.properties, " > ", l.max_properties));
  }
  if (s.depth > l.max_depth) over.push_back(absl::StrCat("depth ", s.depth, " > ", l.max_depth));
  if (s.string_chars > l.max_string_chars) {
    over.push_back(absl::StrCat("string chars ", s.string_chars, " > ", l.max_string_chars));
  }
  if (s.largest_enum > l.max_single_enum && s.largest_enum_chars > l.max_large_enum_chars) {
    over.push_back(absl::StrCat("an enum of ", s.largest_enum, " values (", s.largest_enum_chars,
                                " chars) > ", l.max_single_enum, " values"));
  }
  return absl::StrJoin(over, ", ");
}

json ObjectsSchema(const Vocabulary& vocabulary, Dialect dialect) {
  // `object` is offered only for untyped domains: in a typed domain answering the root type is
  // always wrong (REFERENCE.md §5.1 counts it as an error).
  std::vector<std::string> types;
  for (const std::string& t : vocabulary.TypeNames()) {
    if (t != kRootType || vocabulary.types.empty()) types.push_back(t);
  }
  json item = ObjectNode(dialect,
                         {{"name", Leaf(dialect, "string")}, {"type", StringEnum(dialect, types)}});
  return ObjectNode(dialect, {{"objects", ArrayOf(dialect, std::move(item))}});
}

bool IsActionLiteral(const Vocabulary& vocabulary, absl::string_view predicate) {
  auto squash = [](absl::string_view s) {
    std::string out;
    for (char c : s) {
      if (c != '-' && c != '_') out.push_back(c);
    }
    return out;
  };
  std::string p = squash(predicate);
  for (const ActionDef& a : vocabulary.actions) {
    if (squash(a.name) == p) return true;
  }
  return false;
}

std::vector<std::string> GroundablePredicates(const Vocabulary& vocabulary,
                                              const std::vector<Object>& objects) {
  std::vector<std::string> names;
  for (const PredicateDef& p : vocabulary.predicates) {
    if (IsActionLiteral(vocabulary, p.name)) continue;
    bool groundable = true;
    for (const Parameter& param : p.params) {
      if (Candidates(vocabulary, objects, param.type).empty()) groundable = false;
    }
    if (groundable) names.push_back(p.name);
  }
  return names;
}

json AtomsSchema(const Vocabulary& vocabulary, const std::vector<Object>& objects, Dialect dialect,
                 const AtomsSchemaOptions& options) {
  std::vector<std::string> predicates =
      options.predicates.empty() ? GroundablePredicates(vocabulary, objects) : options.predicates;
  json defs = json::object();
  auto arg = [&](const std::string& type) -> json {
    if (options.string_args) return Leaf(dialect, "string");
    std::vector<std::string> names = Candidates(vocabulary, objects, type);
    if (Inline(dialect)) return StringEnum(dialect, names);
    std::string def = absl::StrCat("T_", type);
    defs[def] = StringEnum(dialect, names);
    return json{{"$ref", absl::StrCat("#/$defs/", def)}};
  };
  std::vector<std::pair<std::string, json>> props;
  for (const std::string& name : predicates) {
    const PredicateDef* p = vocabulary.FindPredicate(name);
    if (p == nullptr) continue;
    json node;
    if (p->params.empty() && !options.literals) {
      node = Leaf(dialect, "boolean");
    } else {
      std::vector<std::pair<std::string, json>> slots;
      for (size_t i = 0; i < p->params.size(); ++i) {
        slots.emplace_back(absl::StrCat("a", i), arg(p->params[i].type));
      }
      if (options.literals) slots.emplace_back("negated", Leaf(dialect, "boolean"));
      node = ArrayOf(dialect, ObjectNode(dialect, slots));
    }
    node["description"] = Signature(*p);
    props.emplace_back(name, std::move(node));
  }
  json root = ObjectNode(dialect, props);
  if (!defs.empty()) root["$defs"] = std::move(defs);
  return root;
}

absl::StatusOr<std::vector<AtomsSchemaPart>> PlanAtomsSchemas(const Vocabulary& vocabulary,
                                                              const std::vector<Object>& objects,
                                                              Dialect dialect, bool literals) {
  SchemaLimits limits = LimitsFor(dialect);
  std::vector<AtomsSchemaPart> parts;
  auto build = [&](const std::vector<std::string>& preds, bool string_args) {
    AtomsSchemaPart part;
    part.predicates = preds;
    part.string_args = string_args;
    part.schema =
        AtomsSchema(vocabulary, objects, dialect, AtomsSchemaOptions{literals, string_args, preds});
    part.size = MeasureSchema(part.schema);
    return part;
  };
  auto fits = [&](const AtomsSchemaPart& part) {
    return ExceededLimits(part.size, limits).empty();
  };
  std::vector<std::string> all = GroundablePredicates(vocabulary, objects);
  if (all.empty()) return parts;
  AtomsSchemaPart full = build(all, false);
  if (fits(full)) {
    parts.push_back(std::move(full));
    return parts;
  }
  std::vector<std::string> current;
  AtomsSchemaPart current_part;
  for (const std::string& p : all) {
    std::vector<std::string> with = current;
    with.push_back(p);
    AtomsSchemaPart candidate = build(with, false);
    if (fits(candidate)) {
      current = std::move(with);
      current_part = std::move(candidate);
      continue;
    }
    if (!current.empty()) parts.push_back(std::move(current_part));
    current.clear();
    AtomsSchemaPart alone = build({p}, false);
    if (fits(alone)) {
      current = {p};
      current_part = std::move(alone);
      continue;
    }
    AtomsSchemaPart loose = build({p}, true);
    if (!fits(loose)) {
      return absl::ResourceExhaustedError(absl::StrCat(
          "schema for predicate '", p, "' exceeds the ", DialectName(dialect),
          " limits even with free-string arguments: ", ExceededLimits(loose.size, limits)));
    }
    parts.push_back(std::move(loose));
  }
  if (!current.empty()) parts.push_back(std::move(current_part));
  return parts;
}

absl::string_view PlanFormName(PlanForm form) {
  switch (form) {
    case PlanForm::kGroundActions:
      return "ground-actions";
    case PlanForm::kLiftedActions:
      return "lifted-actions";
    case PlanForm::kFreeText:
      return "free-text";
  }
  return "unknown";
}

json PlanSchema(const Vocabulary& vocabulary, const std::vector<Object>& objects,
                const std::vector<GroundAction>& actions, Dialect dialect, PlanForm form) {
  json item;
  if (form == PlanForm::kGroundActions) {
    std::vector<std::string> names;
    for (const GroundAction& a : actions) names.push_back(a.ToString());
    item = StringEnum(dialect, names);
  } else if (form == PlanForm::kLiftedActions) {
    std::vector<std::string> action_names, object_names;
    for (const ActionDef& a : vocabulary.actions) action_names.push_back(a.name);
    for (const Object& o : objects) object_names.push_back(o.name);
    for (const Object& o : vocabulary.constants) {
      if (std::find(object_names.begin(), object_names.end(), o.name) == object_names.end()) {
        object_names.push_back(o.name);
      }
    }
    json args = object_names.empty() ? Leaf(dialect, "string") : StringEnum(dialect, object_names);
    item = ObjectNode(dialect, {{"name", StringEnum(dialect, action_names)},
                                {"args", ArrayOf(dialect, std::move(args))}});
  } else {
    item = Leaf(dialect, "string");
  }
  return ObjectNode(dialect, {{"plan", ArrayOf(dialect, std::move(item))}});
}

PlanForm ChoosePlanForm(const Vocabulary& vocabulary, const std::vector<Object>& objects,
                        const std::vector<GroundAction>& actions, Dialect dialect) {
  const SchemaLimits limits = LimitsFor(dialect);
  for (PlanForm form : {PlanForm::kGroundActions, PlanForm::kLiftedActions}) {
    if (form == PlanForm::kGroundActions && actions.empty()) continue;
    json schema = PlanSchema(vocabulary, objects, actions, dialect, form);
    if (ExceededLimits(MeasureSchema(schema), limits).empty()) return form;
  }
  return PlanForm::kFreeText;
}

json StateScoreSchema(Dialect dialect) {
  return ObjectNode(dialect, {{"steps_to_goal", Leaf(dialect, "integer")}});
}

}  // namespace symbolizer::vlm
