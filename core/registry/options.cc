#include "core/registry/options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "nlohmann/json.hpp"

namespace symbolizer {
namespace {

using Type = OptionSpec::Type;

// Shortest text that reads back as `v` (so defaults print as users write them).
std::string NumberText(double v) {
  if (std::floor(v) == v && std::fabs(v) < 9e15) return absl::StrCat(static_cast<int64_t>(v));
  return absl::StrCat(v);
}

const char* TypeName(Type type) {
  switch (type) {
    case Type::kInt:
      return "an integer";
    case Type::kDouble:
      return "a number";
    case Type::kBool:
      return "true or false";
    case Type::kString:
      return "a string";
    case Type::kChoice:
      return "a choice";
    case Type::kObject:
      return "a JSON object";
  }
  return "a value";
}

// Checks `text` against `spec`; fills value's integer (kInt) or number (kDouble, kBool).
absl::Status ReadValue(const OptionSpec& spec, const std::string& text, int64_t& integer,
                       double& number) {
  switch (spec.type) {
    case Type::kInt: {
      int64_t v = 0;
      if (absl::SimpleAtoi(text, &v) && v >= spec.int_min && v <= spec.int_max) {
        integer = v;
        return absl::OkStatus();
      }
      break;
    }
    case Type::kDouble: {
      double v = 0;
      if (absl::SimpleAtod(text, &v) && std::isfinite(v) && v >= spec.min && v <= spec.max) {
        number = v;
        return absl::OkStatus();
      }
      break;
    }
    case Type::kBool: {
      bool v = false;
      if (absl::SimpleAtob(text, &v)) {
        number = v ? 1 : 0;
        return absl::OkStatus();
      }
      break;
    }
    case Type::kChoice:
      if (std::find(spec.choices.begin(), spec.choices.end(), text) != spec.choices.end()) {
        return absl::OkStatus();
      }
      break;
    case Type::kString:
      return absl::OkStatus();
    case Type::kObject: {
      nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
      if (j.is_object()) return absl::OkStatus();
      break;
    }
  }
  return absl::InvalidArgumentError(absl::StrCat("must be ", DescribeType(spec)));
}

OptionSpec Spec(std::string name, Type type, std::string doc, std::string default_text) {
  OptionSpec spec;
  spec.name = std::move(name);
  spec.type = type;
  spec.doc = std::move(doc);
  spec.default_text = std::move(default_text);
  return spec;
}

}  // namespace

OptionSpec IntOption(std::string name, int64_t default_value, int64_t min, int64_t max,
                     std::string doc) {
  OptionSpec spec = Spec(std::move(name), Type::kInt, std::move(doc), absl::StrCat(default_value));
  spec.min = static_cast<double>(min);
  spec.max = static_cast<double>(max);
  spec.int_min = min;
  spec.int_max = max;
  return spec;
}
OptionSpec DoubleOption(std::string name, double default_value, double min, double max,
                        std::string doc) {
  OptionSpec spec = Spec(std::move(name), Type::kDouble, std::move(doc), NumberText(default_value));
  spec.min = min;
  spec.max = max;
  return spec;
}
OptionSpec BoolOption(std::string name, bool default_value, std::string doc) {
  return Spec(std::move(name), Type::kBool, std::move(doc), default_value ? "true" : "false");
}
OptionSpec StringOption(std::string name, std::string default_value, std::string doc) {
  return Spec(std::move(name), Type::kString, std::move(doc), std::move(default_value));
}
OptionSpec ChoiceOption(std::string name, std::string default_value,
                        std::vector<std::string> choices, std::string doc) {
  OptionSpec spec = Spec(std::move(name), Type::kChoice, std::move(doc), std::move(default_value));
  spec.choices = std::move(choices);
  return spec;
}
OptionSpec ObjectOption(std::string name, std::string doc) {
  return Spec(std::move(name), Type::kObject, std::move(doc), "");
}

std::string DescribeType(const OptionSpec& spec) {
  std::string out;
  switch (spec.type) {
    case Type::kInt:
      out = absl::StrCat(TypeName(spec.type), " in [", spec.int_min, ", ", spec.int_max, "]");
      break;
    case Type::kDouble:
      out = absl::StrCat(TypeName(spec.type), " in [", NumberText(spec.min), ", ",
                         NumberText(spec.max), "]");
      break;
    case Type::kChoice:
      out = absl::StrCat("one of ", absl::StrJoin(spec.choices, "|"));
      break;
    default:
      out = TypeName(spec.type);
  }
  if (!spec.default_text.empty()) absl::StrAppend(&out, ", default ", spec.default_text);
  return out;
}

absl::StatusOr<Options> Options::FromText(const OptionSchema& schema,
                                          const std::map<std::string, std::string>& values,
                                          absl::string_view component) {
  Options out;
  for (const OptionSpec& spec : schema) {
    Value v{spec.type, spec.default_text};
    if (!v.text.empty() && spec.type != Type::kString &&
        !ReadValue(spec, v.text, v.integer, v.number).ok()) {
      std::fprintf(stderr, "%s: default of option %s does not fit its type\n",
                   std::string(component).c_str(), spec.name.c_str());
      std::abort();
    }
    out.values_[spec.name] = std::move(v);
  }
  for (const auto& [name, text] : values) {
    auto it = out.values_.find(name);
    if (it == out.values_.end()) {
      std::vector<std::string> names;
      for (const OptionSpec& spec : schema) names.push_back(spec.name);
      return absl::InvalidArgumentError(absl::StrCat(
          component, " has no option '", name, "'",
          names.empty() ? std::string(" (it takes none)")
                        : absl::StrCat(" (options: ", absl::StrJoin(names, ", "), ")")));
    }
    // A structured binding cannot be captured before C++20 (clang 14 refuses it).
    const std::string& given_name = name;
    const OptionSpec& spec = *std::find_if(
        schema.begin(), schema.end(), [&](const OptionSpec& s) { return s.name == given_name; });
    Value& v = it->second;
    if (absl::Status s = ReadValue(spec, text, v.integer, v.number); !s.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat(component, ": option ", name, "=", text, " ", s.message()));
    }
    v.text = text;
    v.given = true;
  }
  return out;
}

absl::StatusOr<Options> Options::FromJson(const OptionSchema& schema, absl::string_view json,
                                          absl::string_view component) {
  std::map<std::string, std::string> values;
  if (!json.empty()) {
    nlohmann::json j = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
    if (!j.is_object()) {
      return absl::InvalidArgumentError(
          absl::StrCat(component, ": options must be a JSON object, got '", json.substr(0, 80),
                       json.size() > 80 ? "...'" : "'"));
    }
    for (const auto& [name, value] : j.items()) {
      // Strings as they are; numbers, bools and objects as JSON text (which the reader
      // checks against the type: "true" is a bool, "2" an integer, "{...}" an object).
      values[name] = value.is_string() ? value.get<std::string>() : value.dump();
    }
  }
  return FromText(schema, values, component);
}

const Options::Value& Options::Get(absl::string_view name, Type type) const {
  auto it = values_.find(name);
  const bool same_kind =
      it != values_.end() &&
      (it->second.type == type || (type == Type::kString && (it->second.type == Type::kChoice ||
                                                             it->second.type == Type::kObject)));
  if (!same_kind) {
    std::fprintf(stderr, "option %s read as %s: not in the component's schema\n",
                 std::string(name).c_str(), TypeName(type));
    std::abort();
  }
  return it->second;
}

int64_t Options::Int(absl::string_view name) const { return Get(name, Type::kInt).integer; }
double Options::Double(absl::string_view name) const { return Get(name, Type::kDouble).number; }
bool Options::Bool(absl::string_view name) const { return Get(name, Type::kBool).number != 0; }
const std::string& Options::String(absl::string_view name) const {
  return Get(name, Type::kString).text;
}
bool Options::Given(absl::string_view name) const {
  auto it = values_.find(name);
  return it != values_.end() && it->second.given;
}

std::string DescribeComponent(absl::string_view name, absl::string_view doc,
                              const OptionSchema& options) {
  std::string out = absl::StrCat(name, ": ", doc, "\n");
  for (const OptionSpec& o : options) {
    absl::StrAppend(&out, "    ", o.name, " (", DescribeType(o), "): ", o.doc, "\n");
  }
  return out;
}

}  // namespace symbolizer
