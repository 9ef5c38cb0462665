// Helpers shared by the grounding tests: ProDG / PDDLGym data through the real PDDL parser, and
// JSON-schema walking for keyword checks.
#ifndef SYMBOLIZER_TESTS_GROUNDING_GROUNDING_TEST_UTIL_H_
#define SYMBOLIZER_TESTS_GROUNDING_GROUNDING_TEST_UTIL_H_

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "core/pddl/pddl.h"
#include "core/task/atom.h"
#include "core/task/vocabulary.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/testing/test_files.h"

namespace symbolizer::testing {

inline std::string SharedDir() { return SYMBOLIZER_SHARED_DIR; }
inline std::string ProdgDir(const std::string& domain) {
  return SharedDir() + "/data/prodg/" + domain;
}

inline pddl::Domain LoadDomain(const std::string& path) {
  auto domain = pddl::ParseDomain(ReadTestFile(path), path);
  EXPECT_TRUE(domain.ok()) << domain.status();
  return domain.ok() ? *domain : pddl::Domain{};
}

struct ProdgCase {
  std::string stem;
  std::string image;  // raw JPEG bytes
  std::string instruction;
  std::vector<Object> objects;
  std::vector<Atom> atoms;
  std::vector<Atom> goal;
};

inline ProdgCase LoadCase(const pddl::Domain& domain, const std::string& dir,
                          const std::string& stem) {
  ProdgCase c;
  c.stem = stem;
  c.image = ReadTestFile(dir + "/observations/" + stem + ".jpg");
  c.instruction = ReadTestFile(dir + "/instructions/" + stem + ".txt");
  while (!c.instruction.empty() && (c.instruction.back() == '\n' || c.instruction.back() == ' ')) {
    c.instruction.pop_back();
  }
  std::string path = dir + "/problems/" + stem + ".pddl";
  auto problem = pddl::ParseProblem(ReadTestFile(path), domain, path);
  EXPECT_TRUE(problem.ok()) << problem.status();
  if (!problem.ok()) return c;
  c.objects = problem->objects;
  c.atoms = problem->init;
  if (auto goal = problem->GoalLiterals()) c.goal = *goal;
  return c;
}

// Every JSON-Schema keyword used anywhere in `schema` (property names and $defs names excluded).
inline void CollectKeywords(const nlohmann::json& node, std::set<std::string>* out) {
  if (node.is_array()) {
    for (const auto& item : node) CollectKeywords(item, out);
    return;
  }
  if (!node.is_object()) return;
  for (const auto& [key, value] : node.items()) {
    out->insert(key);
    if ((key == "properties" || key == "$defs") && value.is_object()) {
      for (const auto& [name, sub] : value.items()) CollectKeywords(sub, out);
    } else if (key != "enum" && key != "required" && key != "propertyOrdering") {
      CollectKeywords(value, out);
    }
  }
}

// Calls `f` on every object node that has "properties".
template <typename F>
void ForEachObjectNode(const nlohmann::json& node, F&& f) {
  if (node.is_array()) {
    for (const auto& item : node) ForEachObjectNode(item, f);
    return;
  }
  if (!node.is_object()) return;
  if (node.contains("properties")) f(node);
  for (const auto& [key, value] : node.items()) {
    if (key == "enum") continue;
    if ((key == "properties" || key == "$defs") && value.is_object()) {
      for (const auto& [name, sub] : value.items()) ForEachObjectNode(sub, f);
    } else {
      ForEachObjectNode(value, f);
    }
  }
}

}  // namespace symbolizer::testing

#endif  // SYMBOLIZER_TESTS_GROUNDING_GROUNDING_TEST_UTIL_H_
