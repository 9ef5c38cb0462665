// ViPlan's Blocksworld and Household domains and their "simple" problem splits (merlerm/ViPlan,
// MIT-style licence, data only), verbatim in sim/data/viplan/ and embedded in the binary.
#include "sim/viplan/viplan_data.h"

#include <algorithm>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/strip.h"
#include "sim/sym_sim_data.h"

namespace symbolizer::sim::viplan {
namespace {

// The embedded .pddl files under `folder`, named by file name without .pddl, in natural order
// (simple_problem_2 before simple_problem_10).
std::vector<NamedProblem> ProblemsIn(absl::string_view folder) {
  std::vector<NamedProblem> out;
  for (const std::string& path : data::EmbeddedFileNames()) {
    absl::string_view name = path;
    if (!absl::ConsumePrefix(&name, folder) || !absl::ConsumeSuffix(&name, ".pddl")) continue;
    out.push_back({std::string(name), std::string(data::EmbeddedFile(path))});
  }
  // By name, a trailing number compared as a number.
  auto key = [](absl::string_view name) {
    size_t digits = name.size();
    while (digits > 0 && absl::ascii_isdigit(name[digits - 1])) --digits;
    return std::make_pair(name.substr(0, digits), name.substr(digits).size());
  };
  std::sort(out.begin(), out.end(), [&](const NamedProblem& a, const NamedProblem& b) {
    return std::make_pair(key(a.name), a.name) < std::make_pair(key(b.name), b.name);
  });
  return out;
}

}  // namespace

absl::string_view ViplanBlocksDomain() {
  return data::EmbeddedFile("viplan/blocksworld/domain.pddl");
}

absl::string_view ViplanHouseholdDomain() {
  return data::EmbeddedFile("viplan/household/domain.pddl");
}

std::vector<NamedProblem> ViplanBlocksSimpleProblems() {
  return ProblemsIn("viplan/blocksworld/problems/simple/");
}

std::vector<NamedProblem> ViplanHouseholdSimpleProblems() {
  return ProblemsIn("viplan/household/simple/");
}

}  // namespace symbolizer::sim::viplan
