#include "sim/viplan/household.h"

#include <algorithm>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/pddl/writer.h"
#include "core/util/rng.h"

namespace symbolizer::sim::viplan {
namespace {

bool Has(const std::set<Atom>& atoms, absl::string_view predicate,
         const std::vector<std::string>& args) {
  return atoms.count(Atom{std::string(predicate), args, false}) > 0;
}

}  // namespace

void CompleteHouseholdInit(const pddl::Domain& domain, uint64_t seed, pddl::Problem& problem) {
  SplitMix64 rng(seed);
  std::set<Atom> init(problem.init.begin(), problem.init.end());
  std::set<Atom> goal;
  if (auto literals = problem.GoalLiterals()) {
    for (const Atom& a : *literals) {
      if (!a.negated) goal.insert(a);
    }
  }
  auto is_movable = [&](const Object& o) { return domain.IsSubtype(o.type, "movable"); };
  auto is_container = [&](const Object& o) { return domain.IsSubtype(o.type, "container"); };
  auto add = [&](Atom atom) {
    if (init.insert(atom).second) problem.init.push_back(std::move(atom));
  };

  // 1. Placement of loose movables.
  std::vector<std::string> furniture, containers;
  for (const Object& o : problem.objects) {
    if (is_container(o))
      containers.push_back(o.name);
    else if (!is_movable(o))
      furniture.push_back(o.name);
  }
  const std::vector<std::string>& supports = furniture.empty() ? containers : furniture;
  for (const Object& o : problem.objects) {
    if (!is_movable(o) || Has(init, "holding", {o.name})) continue;
    bool placed = false;
    for (const Atom& a : init) {
      if ((a.predicate == "inside" || a.predicate == "ontop") && !a.args.empty() &&
          a.args[0] == o.name) {
        placed = true;
      }
    }
    if (placed) continue;
    std::vector<std::string> admissible;
    for (const std::string& s : supports) {
      if (s != o.name && !goal.count(Atom{"ontop", {o.name, s}, false})) admissible.push_back(s);
    }
    if (admissible.empty()) continue;
    add(Atom{"ontop", {o.name, admissible[rng.Below(admissible.size())]}, false});
  }

  // 2. Where the agent starts.
  for (const Atom& a : init) {
    if (a.predicate == "reachable") return;
  }
  auto hidden = [&](const std::string& name) {
    for (const Atom& a : init) {
      if (a.predicate == "inside" && a.args.size() == 2 && a.args[0] == name &&
          !Has(init, "open", {a.args[1]})) {
        return true;
      }
    }
    return false;
  };
  std::vector<const Object*> candidates;
  for (const Object& o : problem.objects) {
    if (!hidden(o.name) && !Has(init, "holding", {o.name})) candidates.push_back(&o);
  }
  if (candidates.empty()) return;
  const Object& start = *candidates[rng.Below(candidates.size())];
  add(Atom{"reachable", {start.name}, false});
  if (is_container(start) && Has(init, "open", {start.name})) {
    const std::set<Atom> snapshot = init;
    for (const Atom& a : snapshot) {
      if (a.predicate == "inside" && a.args.size() == 2 && a.args[1] == start.name) {
        add(Atom{"reachable", {a.args[0]}, false});
      }
    }
  }
}

std::string WriteHouseholdProblem(const pddl::Domain& domain, const pddl::Problem& problem) {
  std::vector<Object> objects;
  for (const Object& o : problem.objects) {
    const bool constant = std::any_of(domain.constants.begin(), domain.constants.end(),
                                      [&](const Object& c) { return c.name == o.name; });
    if (!constant) objects.push_back(o);
  }
  // The writer takes goal literals; the goal formula (forall, or, ...) is written as it is.
  std::string text =
      pddl::WriteProblem(problem.domain_name, problem.name, objects, problem.init, {});
  const absl::string_view empty_goal = "(:goal (and)))\n";
  text.resize(text.size() - empty_goal.size());
  absl::StrAppend(&text, "(:goal ", pddl::FormulaToString(problem.goal), "))\n");
  return text;
}

std::string DescribeHousehold(const Vocabulary& vocabulary, const std::vector<Object>& objects,
                              const std::vector<Atom>& atoms) {
  std::set<Atom> holds(atoms.begin(), atoms.end());
  std::vector<std::string> names, lines, held, reach;
  for (const Object& o : objects) {
    names.push_back(o.type == kRootType ? o.name : absl::StrCat(o.name, " (", o.type, ")"));
  }
  lines.push_back(absl::StrCat("Objects: ", absl::StrJoin(names, ", "), "."));
  for (const Object& o : objects) {
    if (vocabulary.IsSubtype(o.type, "container")) {
      lines.push_back(
          absl::StrCat(o.name, Has(holds, "open", {o.name}) ? " is open." : " is closed."));
    }
  }
  for (const Atom& a : atoms) {
    if (a.negated) continue;
    if (a.predicate == "inside" && a.args.size() == 2) {
      lines.push_back(absl::StrCat(a.args[0], " is inside ", a.args[1], "."));
    } else if (a.predicate == "ontop" && a.args.size() == 2) {
      lines.push_back(absl::StrCat(a.args[0], " is on top of ", a.args[1], "."));
    } else if (a.predicate == "nextto" && a.args.size() == 2) {
      lines.push_back(absl::StrCat(a.args[0], " is next to ", a.args[1], "."));
    } else if (a.predicate == "sliced" && a.args.size() == 1) {
      lines.push_back(absl::StrCat(a.args[0], " is sliced."));
    } else if (a.predicate == "holding" && a.args.size() == 1) {
      held.push_back(a.args[0]);
    } else if (a.predicate == "reachable" && a.args.size() == 1) {
      reach.push_back(a.args[0]);
    }
  }
  lines.push_back(held.empty() ? "Your hand is empty."
                               : absl::StrCat("You are holding ", absl::StrJoin(held, ", "), "."));
  lines.push_back(reach.empty() ? "Nothing is within reach."
                                : absl::StrCat("Within reach: ", absl::StrJoin(reach, ", "), "."));
  return absl::StrJoin(lines, "\n") + "\n";
}

}  // namespace symbolizer::sim::viplan
