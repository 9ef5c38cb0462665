// Schema builder: enums from the vocabulary (types, subtype-aware argument candidates), each
// provider dialect's keyword rules, splitting past limits, and the schema sizes of the ProDG and
// PDDLGym domains (printed as a table).
#include "core/grounding/vlm/schema.h"

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/grounding/grounding_test_util.h"
#include "tests/testing/test_files.h"

namespace symbolizer::vlm {
namespace {

using ::symbolizer::testing::CollectKeywords;
using ::symbolizer::testing::ForEachObjectNode;
using ::symbolizer::testing::LoadCase;
using ::symbolizer::testing::LoadDomain;
using ::symbolizer::testing::ProdgDir;
using ::testing::ElementsAre;
using ::testing::UnorderedElementsAre;
using ::testing::UnorderedElementsAreArray;

constexpr Dialect kAllDialects[] = {Dialect::kOpenAiStrict, Dialect::kVllm,    Dialect::kLlamaCpp,
                                    Dialect::kOllama,       Dialect::kMistral, Dialect::kGeminiJson,
                                    Dialect::kGeminiOpenApi};

AtomsSchemaOptions Lit(bool literals) {
  AtomsSchemaOptions o;
  o.literals = literals;
  return o;
}

std::vector<std::string> Strings(const json& array) {
  std::vector<std::string> out;
  for (const json& v : array) out.push_back(v.get<std::string>());
  return out;
}

// The enum an argument slot resolves to, following a $ref if there is one.
std::vector<std::string> SlotEnum(const json& schema, const std::string& predicate,
                                  const std::string& slot) {
  const json& node = schema["properties"][predicate]["items"]["properties"][slot];
  if (node.contains("$ref")) {
    std::string ref = node["$ref"].get<std::string>();
    return Strings(schema["$defs"][ref.substr(std::string("#/$defs/").size())]["enum"]);
  }
  return Strings(node["enum"]);
}

TEST(SchemaTest, ObjectTypesAreTheDomainTypes) {
  Vocabulary blocks = LoadDomain(ProdgDir("blocksworld") + "/domain.pddl").vocabulary();
  json schema = ObjectsSchema(blocks, Dialect::kOpenAiStrict);
  const json& item = schema["properties"]["objects"]["items"];
  EXPECT_THAT(Strings(item["properties"]["type"]["enum"]), UnorderedElementsAre("block", "robot"));
  EXPECT_EQ(item["properties"]["name"]["type"], "string");

  // Untyped domain: everything is an `object`.
  Vocabulary hanoi = LoadDomain(ProdgDir("hanoi") + "/domain.pddl").vocabulary();
  json h = ObjectsSchema(hanoi, Dialect::kGeminiJson);
  EXPECT_THAT(Strings(h["properties"]["objects"]["items"]["properties"]["type"]["enum"]),
              ElementsAre("object"));

  // Typed domain with `object` as an explicit parent: the root type is not offered.
  Vocabulary cooking = LoadDomain(ProdgDir("cooking") + "/domain.pddl").vocabulary();
  json c = ObjectsSchema(cooking, Dialect::kOpenAiStrict);
  EXPECT_THAT(Strings(c["properties"]["objects"]["items"]["properties"]["type"]["enum"]),
              UnorderedElementsAre("location", "vegetable", "tool", "robot"));
}

TEST(SchemaTest, ArgumentEnumsFollowParameterTypesWithSubtypes) {
  pddl::Domain domain = LoadDomain(ProdgDir("cooking") + "/domain.pddl");
  Vocabulary v = domain.vocabulary();
  auto c = LoadCase(domain, ProdgDir("cooking"), "problem1");
  std::vector<std::string> all, locations, vegetables, robots;
  for (const Object& o : c.objects) {
    all.push_back(o.name);
    if (o.type == "location") locations.push_back(o.name);
    if (o.type == "vegetable") vegetables.push_back(o.name);
    if (o.type == "robot") robots.push_back(o.name);
  }
  ASSERT_FALSE(locations.empty());
  ASSERT_FALSE(vegetables.empty());
  for (Dialect d : {Dialect::kOpenAiStrict, Dialect::kLlamaCpp, Dialect::kGeminiOpenApi}) {
    SCOPED_TRACE(DialectName(d));
    json s = AtomsSchema(v, c.objects, d, {});
    EXPECT_THAT(SlotEnum(s, "at", "a0"), UnorderedElementsAreArray(all));  // ?obj - object
    EXPECT_THAT(SlotEnum(s, "at", "a1"), UnorderedElementsAreArray(locations));
    EXPECT_THAT(SlotEnum(s, "is-whole", "a0"), UnorderedElementsAreArray(vegetables));
    EXPECT_THAT(SlotEnum(s, "carry", "a0"), UnorderedElementsAreArray(robots));
    EXPECT_FALSE(s["properties"]["at"]["items"]["properties"].contains("negated"));
  }
  json goal = AtomsSchema(v, c.objects, Dialect::kOpenAiStrict, Lit(true));
  EXPECT_EQ(goal["properties"]["at"]["items"]["properties"]["negated"]["type"], "boolean");
}

TEST(SchemaTest, PredicatesWithoutCandidatesAndActionLiteralsAreLeftOut) {
  Vocabulary v = LoadDomain(ProdgDir("blocksworld") + "/domain.pddl").vocabulary();
  // No robot seen: handempty/handfull cannot hold of anything.
  std::vector<Object> blocks = {{"a", "block"}, {"b", "block"}};
  EXPECT_THAT(GroundablePredicates(v, blocks),
              UnorderedElementsAre("on", "ontable", "clear", "holding"));
  Vocabulary gym =
      LoadDomain(::symbolizer::testing::SharedDir() + "/data/pddlgym/blocks.pddl").vocabulary();
  std::vector<Object> with_robot = {{"a", "block"}, {"robot", "robot"}};
  std::vector<std::string> preds = GroundablePredicates(gym, with_robot);
  for (const char* literal : {"pickup", "putdown", "stack", "unstack"}) {
    EXPECT_TRUE(IsActionLiteral(gym, literal)) << literal;
    EXPECT_EQ(std::count(preds.begin(), preds.end(), literal), 0) << literal;
  }
  EXPECT_FALSE(IsActionLiteral(gym, "on"));
}

TEST(SchemaTest, ZeroArityPredicates) {
  Vocabulary v =
      LoadDomain(::symbolizer::testing::SharedDir() + "/data/pddlgym/blocks_operator_actions.pddl")
          .vocabulary();
  std::vector<Object> objects = {{"a", "block"}};
  json state = AtomsSchema(v, objects, Dialect::kOpenAiStrict, {});
  EXPECT_EQ(state["properties"]["handempty"]["type"], "boolean");
  json goal = AtomsSchema(v, objects, Dialect::kOpenAiStrict, Lit(true));
  EXPECT_THAT(goal["properties"]["handempty"]["items"]["required"], ElementsAre("negated"));
}

class DialectTest : public ::testing::TestWithParam<Dialect> {};

TEST_P(DialectTest, KeywordsFitTheProvider) {
  Dialect d = GetParam();
  for (const char* name : {"blocksworld", "cooking", "hanoi"}) {
    SCOPED_TRACE(name);
    pddl::Domain domain = LoadDomain(ProdgDir(name) + "/domain.pddl");
    Vocabulary v = domain.vocabulary();
    auto c = LoadCase(domain, ProdgDir(name), "problem2");
    for (const json& s : {ObjectsSchema(v, d), AtomsSchema(v, c.objects, d, {}),
                          AtomsSchema(v, c.objects, d, Lit(true))}) {
      std::set<std::string> keywords;
      CollectKeywords(s, &keywords);
      // Left out everywhere: nobody enforces them and some reject them (VLM_APIS.md §6).
      for (const char* banned : {"uniqueItems", "const", "allOf", "not", "maxItems", "minItems",
                                 "pattern", "minLength", "maxLength", "oneOf", "anyOf"}) {
        EXPECT_EQ(keywords.count(banned), 0u) << banned << " in " << s.dump();
      }
      EXPECT_TRUE(s["type"] == "object" || s["type"] == "OBJECT");  // object root (OpenAI rule)
      bool inline_only = d == Dialect::kLlamaCpp || d == Dialect::kOllama ||
                         d == Dialect::kMistral || d == Dialect::kGeminiOpenApi;
      if (inline_only) {
        EXPECT_EQ(keywords.count("$ref"), 0u);
        EXPECT_EQ(keywords.count("$defs"), 0u);
      }
      ForEachObjectNode(s, [&](const json& node) {
        std::vector<std::string> keys;
        for (const auto& [k, unused] : node["properties"].items()) keys.push_back(k);
        // Strict mode: every property required.
        EXPECT_THAT(Strings(node["required"]), UnorderedElementsAreArray(keys));
        if (d == Dialect::kGeminiOpenApi) {
          EXPECT_EQ(node["type"], "OBJECT");
          EXPECT_FALSE(node.contains("additionalProperties"));
        } else {
          EXPECT_EQ(node["additionalProperties"], false) << node.dump();
        }
        if (d == Dialect::kGeminiJson || d == Dialect::kGeminiOpenApi) {
          EXPECT_EQ(Strings(node["propertyOrdering"]), Strings(node["required"]));
        } else {
          EXPECT_FALSE(node.contains("propertyOrdering"));
        }
        for (const auto& [k, sub] : node["properties"].items()) {
          // Gemini: a $ref node may carry no sibling keywords.
          if (sub.contains("$ref")) {
            EXPECT_EQ(sub.size(), 1u) << sub.dump();
          }
        }
      });
      EXPECT_EQ(ExceededLimits(MeasureSchema(s), LimitsFor(d)), "");
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllDialects, DialectTest, ::testing::ValuesIn(kAllDialects),
                         [](const auto& info) {
                           std::string n(DialectName(info.param));
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

Vocabulary BigVocabulary() {
  Vocabulary v;
  v.domain_name = "big";
  v.types = {{"block", {}}};
  for (const char* name : {"on", "above", "left-of", "near"}) {
    v.predicates.push_back({name, {{"?x", "block"}, {"?y", "block"}}});
  }
  for (const char* name : {"clear", "ontable", "red", "heavy"}) {
    v.predicates.push_back({name, {{"?x", "block"}}});
  }
  return v;
}

std::vector<Object> Blocks(int n) {
  std::vector<Object> out;
  for (int i = 0; i < n; ++i) out.push_back({absl::StrCat("block", i), "block"});
  return out;
}

TEST(SchemaTest, MeasureCountsExpandedRefs) {
  Vocabulary v = BigVocabulary();
  json s = AtomsSchema(v, Blocks(10), Dialect::kOpenAiStrict, {});
  SchemaSize size = MeasureSchema(s);
  // 4 binary predicates x 2 slots + 4 unary = 12 slots of 10 values each, through one $def.
  EXPECT_EQ(size.enum_values, 120);
  EXPECT_EQ(size.largest_enum, 10);
  EXPECT_EQ(s["$defs"].size(), 1u);
  EXPECT_EQ(size.bytes, s.dump().size());
}

TEST(SchemaTest, SplitsPastOpenAiEnumBudget) {
  Vocabulary v = BigVocabulary();
  std::vector<Object> objects = Blocks(200);  // 12 slots x 200 = 2400 enum values > 1000
  auto parts = PlanAtomsSchemas(v, objects, Dialect::kOpenAiStrict, false);
  ASSERT_TRUE(parts.ok()) << parts.status();
  ASSERT_GT(parts->size(), 1u);
  std::vector<std::string> covered;
  for (const AtomsSchemaPart& p : *parts) {
    EXPECT_FALSE(p.string_args);
    EXPECT_EQ(ExceededLimits(p.size, LimitsFor(Dialect::kOpenAiStrict)), "");
    EXPECT_EQ(p.size.enum_values, MeasureSchema(p.schema).enum_values);
    covered.insert(covered.end(), p.predicates.begin(), p.predicates.end());
  }
  EXPECT_THAT(covered, UnorderedElementsAreArray(GroundablePredicates(v, objects)));
}

TEST(SchemaTest, FallsBackToStringArgumentsWhenOnePredicateIsTooLarge) {
  Vocabulary v = BigVocabulary();
  auto openai = PlanAtomsSchemas(v, Blocks(1200), Dialect::kOpenAiStrict, false);
  ASSERT_TRUE(openai.ok()) << openai.status();
  for (const AtomsSchemaPart& p : *openai) {
    EXPECT_TRUE(p.string_args);
    EXPECT_EQ(p.predicates.size(), 1u);
    EXPECT_EQ(p.size.enum_values, 0);
  }
  // Gemini: no enum above ~90 values (community limit), so 120 objects already fall back.
  auto gemini = PlanAtomsSchemas(v, Blocks(120), Dialect::kGeminiJson, true);
  ASSERT_TRUE(gemini.ok());
  EXPECT_TRUE((*gemini)[0].string_args);
  // ... and 40 do not.
  auto small = PlanAtomsSchemas(v, Blocks(40), Dialect::kGeminiJson, true);
  ASSERT_TRUE(small.ok());
  ASSERT_EQ(small->size(), 1u);
  EXPECT_FALSE((*small)[0].string_args);
}

// The closing note's figures: schema sizes of every ProDG and PDDLGym domain, at its largest
// problem, per dialect. Also checks they fit without splitting.
TEST(SchemaTest, ReportSchemaSizes) {
  struct Entry {
    std::string label, domain, problems;
  };
  std::string shared = ::symbolizer::testing::SharedDir() + "/data";
  std::vector<Entry> entries;
  for (const char* d : {"blocksworld", "cooking", "hanoi"}) {
    entries.push_back(
        {absl::StrCat("prodg/", d), ProdgDir(d) + "/domain.pddl", ProdgDir(d) + "/problems"});
  }
  for (const char* d :
       {"blocks", "blocks_operator_actions", "blocks_medium", "hanoi", "hanoi_operator_actions"}) {
    entries.push_back({absl::StrCat("pddlgym/", d), absl::StrCat(shared, "/pddlgym/", d, ".pddl"),
                       absl::StrCat(shared, "/pddlgym/", d)});
  }
  std::cout << "| domain | objects | stage | dialect | bytes | enum values | largest enum | "
               "parts |\n|---|---|---|---|---|---|---|---|\n";
  for (const Entry& e : entries) {
    pddl::Domain domain = LoadDomain(e.domain);
    Vocabulary v = domain.vocabulary();
    std::vector<Object> largest;
    for (const auto& file : std::filesystem::directory_iterator(e.problems)) {
      std::string text = ReadTestFile(file.path().string());
      auto problem = pddl::ParseProblem(text, domain, file.path().string());
      ASSERT_TRUE(problem.ok()) << problem.status();
      if (problem->objects.size() > largest.size()) largest = problem->objects;
    }
    for (Dialect d : {Dialect::kOpenAiStrict, Dialect::kGeminiJson, Dialect::kGeminiOpenApi,
                      Dialect::kLlamaCpp}) {
      auto row = [&](const char* stage, const json& s, size_t parts) {
        SchemaSize size = MeasureSchema(s);
        std::cout << "| " << e.label << " | " << largest.size() << " | " << stage << " | "
                  << DialectName(d) << " | " << size.bytes << " | " << size.enum_values << " | "
                  << size.largest_enum << " | " << parts << " |\n";
      };
      row("objects", ObjectsSchema(v, d), 1);
      for (bool literals : {false, true}) {
        auto parts = PlanAtomsSchemas(v, largest, d, literals);
        ASSERT_TRUE(parts.ok()) << parts.status();
        ASSERT_FALSE(parts->empty());
        // Sizes of the whole (unsplit) schema; parts > 1 means it had to be split.
        row(literals ? "goal" : "atoms", AtomsSchema(v, largest, d, Lit(literals)), parts->size());
        if (!absl::StartsWith(e.label, "pddlgym/blocks_medium")) {
          EXPECT_EQ(parts->size(), 1u) << e.label << " " << DialectName(d);
          EXPECT_FALSE((*parts)[0].string_args);
        }
      }
    }
  }
}

}  // namespace
}  // namespace symbolizer::vlm
