// Typed options of a registered component (an engine, a world, a grounder backend, ...): the
// schema says what each option accepts, one reader validates what a user wrote against it,
// whether it came as name=value text (engine options, CLI flags) or as a JSON object (world
// options), and the same schema prints the help. In the spirit of Fast Downward's plugin
// features: a component declares its options once and nothing else can drift from them.
#ifndef SYMBOLIZER_CORE_REGISTRY_OPTIONS_H_
#define SYMBOLIZER_CORE_REGISTRY_OPTIONS_H_

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace symbolizer {

struct OptionSpec {
  enum class Type { kInt, kDouble, kBool, kString, kChoice, kObject };
  std::string name;
  Type type = Type::kString;
  std::string doc;           // one line
  std::string default_text;  // as a user would write it; empty: unset unless given
  double min = 0;            // kInt, kDouble: inclusive bounds (kInt: as shown and sent)
  double max = 0;
  std::vector<std::string> choices;  // kChoice
  int64_t int_min = 0;               // kInt: the exact bounds values are checked against
  int64_t int_max = 0;
};
using OptionSchema = std::vector<OptionSpec>;

OptionSpec IntOption(std::string name, int64_t default_value, int64_t min, int64_t max,
                     std::string doc);
OptionSpec DoubleOption(std::string name, double default_value, double min, double max,
                        std::string doc);
OptionSpec BoolOption(std::string name, bool default_value, std::string doc);
OptionSpec StringOption(std::string name, std::string default_value, std::string doc);
OptionSpec ChoiceOption(std::string name, std::string default_value,
                        std::vector<std::string> choices, std::string doc);
// A JSON object the component reads itself (e.g. a camera); `doc` names its keys.
OptionSpec ObjectOption(std::string name, std::string doc);

// An integer option's bound from the double it travels as (OptionInfo.min/max): the nearest
// int64, so INT64_MAX, sent as 2^63, comes back exact.
inline int64_t IntBoundOf(double v) {
  constexpr double kTwoTo63 = 9223372036854775808.0;
  if (std::isnan(v)) return 0;
  if (v >= kTwoTo63) return std::numeric_limits<int64_t>::max();
  if (v <= -kTwoTo63) return std::numeric_limits<int64_t>::min();
  return std::llround(v);
}

// "int in [1, 2], default 2", "one of low|high, default low", ... (for help texts).
std::string DescribeType(const OptionSpec& spec);

// Option values checked against a schema. Reading a name the schema does not declare is a
// programming error and aborts.
class Options {
 public:
  Options() = default;

  // From name -> value text, e.g. {"width", "2"}. INVALID_ARGUMENT naming `component`, the
  // option and what it accepts, for an unknown name or a value of the wrong type or range.
  static absl::StatusOr<Options> FromText(const OptionSchema& schema,
                                          const std::map<std::string, std::string>& values,
                                          absl::string_view component);
  // From a JSON object ("" and "{}" give the defaults); errors as FromText.
  static absl::StatusOr<Options> FromJson(const OptionSchema& schema, absl::string_view json,
                                          absl::string_view component);

  int64_t Int(absl::string_view name) const;
  double Double(absl::string_view name) const;
  bool Bool(absl::string_view name) const;
  // kString, kChoice; kObject gives the object's JSON text ("" when not given).
  const std::string& String(absl::string_view name) const;
  // Whether the user gave the option (rather than its default applying).
  bool Given(absl::string_view name) const;

 private:
  struct Value {
    OptionSpec::Type type;
    std::string text;
    double number = 0;    // kDouble, kBool
    int64_t integer = 0;  // kInt: exact (a double would round above 2^53)
    bool given = false;
  };
  const Value& Get(absl::string_view name, OptionSpec::Type type) const;
  absl::flat_hash_map<std::string, Value> values_;
};

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_REGISTRY_OPTIONS_H_
