#include "core/registry/registry.h"

#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"

namespace symbolizer {
namespace {

OptionSchema Schema() {
  return {IntOption("width", 2, 1, 2, "novelty width"),
          DoubleOption("scale", 0.5, 0, 1, "a fraction"),
          BoolOption("verbose", false, "say more"),
          ChoiceOption("ties", "low", {"low", "high"}, "tie breaking"),
          StringOption("label", "", "free text"),
          ObjectOption("camera", "keys eye, target")};
}

TEST(Options, DefaultsApplyAndGivenValuesAreTyped) {
  absl::StatusOr<Options> none = Options::FromText(Schema(), {}, "engine x");
  ASSERT_TRUE(none.ok()) << none.status();
  EXPECT_EQ(none->Int("width"), 2);
  EXPECT_DOUBLE_EQ(none->Double("scale"), 0.5);
  EXPECT_FALSE(none->Bool("verbose"));
  EXPECT_EQ(none->String("ties"), "low");
  EXPECT_FALSE(none->Given("width"));

  absl::StatusOr<Options> some = Options::FromText(
      Schema(), {{"width", "1"}, {"verbose", "true"}, {"ties", "high"}, {"label", "a b"}},
      "engine x");
  ASSERT_TRUE(some.ok()) << some.status();
  EXPECT_EQ(some->Int("width"), 1);
  EXPECT_TRUE(some->Bool("verbose"));
  EXPECT_EQ(some->String("ties"), "high");
  EXPECT_EQ(some->String("label"), "a b");
  EXPECT_TRUE(some->Given("width"));
}

TEST(Options, TextAndJsonAreOneDialect) {
  absl::StatusOr<Options> json =
      Options::FromJson(Schema(), R"({"width": 1, "scale": 0.25, "verbose": true, "ties": "high",
                    "camera": {"eye": [1, 2, 3]}})",
                        "world w");
  ASSERT_TRUE(json.ok()) << json.status();
  EXPECT_EQ(json->Int("width"), 1);
  EXPECT_DOUBLE_EQ(json->Double("scale"), 0.25);
  EXPECT_TRUE(json->Bool("verbose"));
  EXPECT_EQ(json->String("ties"), "high");
  EXPECT_EQ(json->String("camera"), R"({"eye":[1,2,3]})");
  EXPECT_TRUE(Options::FromJson(Schema(), "", "world w").ok());
  EXPECT_TRUE(Options::FromJson(Schema(), "{}", "world w").ok());
}

// Integers are kept as int64, not doubles: a seed above 2^53 (where doubles skip odd numbers)
// and the int64 extremes read back exactly from k=v text and from JSON; one past is refused.
TEST(Options, IntsAreExactInt64ThroughTextAndJson) {
  constexpr int64_t kMax = std::numeric_limits<int64_t>::max();
  const OptionSchema schema = {IntOption("seed", 0, 0, kMax, "a seed")};
  for (const int64_t seed : {int64_t{9007199254740993}, int64_t{1234567890123456789}, kMax}) {
    absl::StatusOr<Options> text =
        Options::FromText(schema, {{"seed", absl::StrCat(seed)}}, "world w");
    ASSERT_TRUE(text.ok()) << text.status();
    EXPECT_EQ(text->Int("seed"), seed);
    absl::StatusOr<Options> json =
        Options::FromJson(schema, absl::StrCat(R"({"seed": )", seed, "}"), "world w");
    ASSERT_TRUE(json.ok()) << json.status();
    EXPECT_EQ(json->Int("seed"), seed);
  }
  EXPECT_FALSE(Options::FromText(schema, {{"seed", "9223372036854775808"}}, "world w").ok());
  EXPECT_FALSE(Options::FromJson(schema, R"({"seed": 9223372036854775808})", "world w").ok());
  EXPECT_FALSE(Options::FromJson(schema, R"({"seed": -1})", "world w").ok());
  EXPECT_EQ(DescribeType(schema[0]), "an integer in [0, 9223372036854775807], default 0");
  // The bounds travel as doubles (OptionInfo.min/max) and come back exact.
  EXPECT_EQ(IntBoundOf(schema[0].max), kMax);
  EXPECT_EQ(IntBoundOf(-1e300), std::numeric_limits<int64_t>::min());
  EXPECT_EQ(IntBoundOf(4096), 4096);
}

TEST(Options, BadValuesNameTheComponentOptionAndWhatItAccepts) {
  struct Case {
    std::map<std::string, std::string> values;
    std::string expected;
  };
  for (const Case& c : std::vector<Case>{
           {{{"width", "3"}}, "engine x: option width=3 must be an integer in [1, 2], default 2"},
           {{{"width", "two"}}, "option width=two must be an integer"},
           {{{"scale", "nan"}}, "option scale=nan must be a number in [0, 1]"},
           {{{"verbose", "maybe"}}, "must be true or false"},
           {{{"ties", "mid"}}, "must be one of low|high, default low"},
           {{{"camera", "[1]"}}, "must be a JSON object"},
           {{{"depth", "1"}}, "engine x has no option 'depth' (options: width, scale"},
       }) {
    absl::StatusOr<Options> read = Options::FromText(Schema(), c.values, "engine x");
    ASSERT_FALSE(read.ok());
    EXPECT_EQ(read.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(read.status().message().find(c.expected), std::string::npos) << read.status();
  }
  EXPECT_NE(Options::FromText({}, {{"a", "1"}}, "engine y").status().message().find("takes none"),
            std::string::npos);
  for (const char* bad : {"[1, 2]", "{", "3", "{\"width\": \"x\"}"}) {
    absl::StatusOr<Options> read = Options::FromJson(Schema(), bad, "world w");
    EXPECT_EQ(read.status().code(), absl::StatusCode::kInvalidArgument) << bad;
  }
}

struct Widget {
  int size;
};

TEST(Registry, CreatesByNameSortedAndNamesTheKnownOnUnknown) {
  Registry<Widget, int> registry("widget");
  registry.Add({"small",
                "a small one",
                {IntOption("size", 1, 1, 9, "how big")},
                [](const Options& o, int extra) -> absl::StatusOr<std::unique_ptr<Widget>> {
                  return std::make_unique<Widget>(Widget{static_cast<int>(o.Int("size")) + extra});
                }});
  registry.Add(
      {"big", "a big one", {}, [](const Options&, int) -> absl::StatusOr<std::unique_ptr<Widget>> {
         return std::make_unique<Widget>(Widget{100});
       }});
  EXPECT_EQ(registry.Names(), (std::vector<std::string>{"big", "small"}));
  absl::StatusOr<std::unique_ptr<Widget>> w = registry.Create("small", {{"size", "3"}}, 10);
  ASSERT_TRUE(w.ok()) << w.status();
  EXPECT_EQ((*w)->size, 13);
  absl::StatusOr<std::unique_ptr<Widget>> j = registry.CreateFromJson("small", R"({"size": 4})", 0);
  ASSERT_TRUE(j.ok()) << j.status();
  EXPECT_EQ((*j)->size, 4);

  absl::StatusOr<std::unique_ptr<Widget>> unknown = registry.Create("huge", {}, 0);
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(unknown.status().message(), "unknown widget 'huge'; known widgets: big, small");
  EXPECT_EQ(registry.Create("small", {{"size", "0"}}, 0).status().message(),
            "widget small: option size=0 must be an integer in [1, 9], default 1");
  EXPECT_EQ(DescribeComponent("small", "a small one", registry.Find("small")->options),
            "small: a small one\n    size (an integer in [1, 9], default 1): how big\n");
}

TEST(RegistryDeathTest, ReadingAnUndeclaredOptionAborts) {
  Options none = *Options::FromText({}, {}, "x");
  EXPECT_DEATH(none.Int("width"), "not in the component's schema");
}

}  // namespace
}  // namespace symbolizer
