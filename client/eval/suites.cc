#include "client/eval/suites.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "absl/strings/strip.h"
#include "core/pddl/pddl.h"
#include "core/util/file_io.h"
#include "core/util/status_macros.h"

namespace symbolizer::eval {
namespace {

namespace fs = std::filesystem;

// The *.pddl files of `dir`, sorted by name (natural order: problem2 before problem10).
absl::StatusOr<std::vector<fs::path>> PddlFiles(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    return absl::NotFoundError(absl::StrCat("data folder ", dir.string(), " does not exist"));
  }
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file() && e.path().extension() == ".pddl") files.push_back(e.path());
  }
  auto key = [](const fs::path& p) {
    const std::string stem = p.stem().string();
    size_t digits = stem.size();
    while (digits > 0 && std::isdigit(static_cast<unsigned char>(stem[digits - 1]))) --digits;
    const long number = digits < stem.size() ? std::stol(stem.substr(digits)) : -1;
    return std::make_pair(stem.substr(0, digits), number);
  };
  std::sort(files.begin(), files.end(),
            [&](const fs::path& a, const fs::path& b) { return key(a) < key(b); });
  return files;
}

void Truncate(std::vector<Instance>& v, int max) {
  if (max > 0 && static_cast<int>(v.size()) > max) v.resize(static_cast<size_t>(max));
}

// Every problem file of a PDDLGym train folder, in `world` with the folder's domain file.
absl::StatusOr<std::vector<Instance>> FolderInstances(const std::string& suite,
                                                      const std::string& group,
                                                      const std::string& world,
                                                      const fs::path& domain_file,
                                                      const fs::path& dir, bool builtin_domain) {
  std::string domain;
  if (!builtin_domain) {
    SYM_ASSIGN_OR_RETURN(domain, ReadFile(domain_file.string()));
  }
  SYM_ASSIGN_OR_RETURN(std::vector<fs::path> files, PddlFiles(dir));
  std::vector<Instance> out;
  for (const fs::path& f : files) {
    Instance instance;
    instance.suite = suite;
    instance.group = group;
    instance.name = absl::StrCat(dir.filename().string(), "/", f.stem().string());
    SYM_ASSIGN_OR_RETURN(std::string problem, ReadFile(f.string()));
    instance.spec = TaskSpec{world, domain, std::move(problem), ""};
    out.push_back(std::move(instance));
  }
  return out;
}

// The registered examples of `world`; empty when the build lacks the world.
std::vector<Instance> ExampleInstances(const std::string& suite, const std::string& group,
                                       const std::string& world,
                                       const sim::WorldRegistry& registry) {
  std::vector<Instance> out;
  for (const sim::WorldEntry* entry : registry.List()) {
    if (entry->name != world || !entry->examples) continue;
    int index = 0;
    for (TaskSpec& spec : entry->examples()) {
      Instance instance;
      instance.suite = suite;
      instance.group = group;
      // Name examples by their (:problem ...) name when the text has one.
      std::string name = absl::StrCat("example", index++);
      if (size_t at = spec.problem_pddl.find("(problem "); at != std::string::npos) {
        size_t begin = at + 9, end = spec.problem_pddl.find(')', begin);
        if (end != std::string::npos) name = spec.problem_pddl.substr(begin, end - begin);
      }
      instance.name = absl::StrCat("example/", name);
      instance.spec = std::move(spec);
      out.push_back(std::move(instance));
    }
  }
  return out;
}

bool HasWorld(const sim::WorldRegistry& registry, const std::string& world) {
  return registry.Find(world).ok();
}

// The split folders under `root` (ViPlan's layout: simple/, medium/, hard/, ...): the three
// named splits first, in difficulty order, then any other folder by name.
std::vector<fs::path> SplitFolders(const fs::path& root) {
  std::vector<fs::path> dirs;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(root, ec)) {
    if (e.is_directory()) dirs.push_back(e.path());
  }
  auto rank = [](const fs::path& p) {
    const std::string n = p.filename().string();
    return std::make_pair(n == "simple" ? 0 : n == "medium" ? 1 : n == "hard" ? 2 : 3, n);
  };
  std::sort(dirs.begin(), dirs.end(),
            [&](const fs::path& a, const fs::path& b) { return rank(a) < rank(b); });
  return dirs;
}

// Where a suite's problems live under --data, and how they are read.
// The suite's world has the suite's name.
struct SuiteData {
  std::string group;     // table row; "%s" is replaced by the split folder's name
  std::string domain;    // domain file under --data; "" for the world's built-in domain
  std::string problems;  // a folder of *.pddl files under --data, or of split folders
  bool splits = false;   // `problems` holds split folders (ViPlan: simple/ medium/ hard/ ...)
};

// Every problem of `data` under `root`; NOT_FOUND when its domain file is missing.
absl::StatusOr<std::vector<Instance>> DataInstances(const std::string& suite, const SuiteData& data,
                                                    const fs::path& root) {
  const fs::path problems = root / data.problems;
  std::vector<fs::path> folders = {problems};
  if (data.splits) folders = SplitFolders(problems);
  const bool builtin_domain = data.domain.empty();
  std::vector<Instance> out;
  for (const fs::path& folder : folders) {
    const std::string group = absl::StrReplaceAll(data.group, {{"%s", folder.filename().string()}});
    SYM_ASSIGN_OR_RETURN(
        std::vector<Instance> more,
        FolderInstances(suite, group, suite, root / data.domain, folder, builtin_domain));
    for (Instance& i : more) out.push_back(std::move(i));
  }
  return out;
}

// A suite over its world's built-in examples, or (with `data`) over the problems under --data
// when their folder is there. Empty when the build lacks the world.
SuiteEntry::Factory WorldSuite(const std::string& name, std::optional<SuiteData> data,
                               const std::string& examples_group) {
  return [=](const Options&, const SuiteOptions& options,
             const sim::WorldRegistry& registry) -> absl::StatusOr<std::vector<Instance>> {
    std::vector<Instance> out;
    if (!HasWorld(registry, name)) return out;  // the world is not in this build
    const fs::path root(options.data_dir);
    std::error_code ec;
    if (data && fs::is_directory(root / data->problems, ec)) {
      SYM_ASSIGN_OR_RETURN(out, DataInstances(name, *data, root));
    } else {
      out = ExampleInstances(name, examples_group, name, registry);
    }
    Truncate(out, options.max_instances);
    return out;
  };
}

// The suites, registered here in report order.
RegistryOf<SuiteEntry> MakeSuiteRegistry() {
  RegistryOf<SuiteEntry> r("suite");
  int rank = 0;
  auto add = [&](std::string name, std::string doc, SuiteEntry::Factory make) {
    r.Add({std::move(name), std::move(doc), {}, std::move(make), rank++});
  };
  // Reads `data` under --data; without its folder, the world's examples (ViPlan's are its
  // simple split).
  auto data_suite = [&](const std::string& name, const std::string& about, SuiteData data) {
    std::string doc = absl::StrCat(about, "; --data ", data.problems,
                                   data.splits ? "/<split>/*.pddl" : "/*.pddl");
    if (!data.domain.empty()) absl::StrAppend(&doc, " with ", data.domain);
    const std::string examples_group = absl::StrReplaceAll(data.group, {{"%s", "simple"}});
    add(name, std::move(doc), WorldSuite(name, std::move(data), examples_group));
  };
  add("prodg",
      "ProDG images and instructions (blocksworld, cooking, hanoi), world pddl, engine astar; "
      "--data prodg/<domain>/",
      [](const Options&, const SuiteOptions& options, const sim::WorldRegistry&) {
        return ProdgInstances((fs::path(options.data_dir) / "prodg").string(),
                              options.max_instances);
      });
  data_suite("sprite-blocks", "PDDLGym Blocks, drawn as sprites",
             {"PDDLGym Blocks", "pddlgym/blocks.pddl", "pddlgym/blocks"});
  data_suite("sprite-hanoi", "PDDLGym Hanoi, drawn as sprites",
             {"PDDLGym Hanoi", "pddlgym/hanoi.pddl", "pddlgym/hanoi"});
  data_suite("sprite-hanoi-color", "PDDLGym Hanoi with coloured discs",
             {"PDDLGym Hanoi Color", "pddlgym/hanoi.pddl", "pddlgym/hanoi"});
  data_suite("bullet-blocks", "PyBullet Blocks (physics), built-in domain",
             {"PyBullet Blocks", "", "pddlgym/blocks_operator_actions"});
  data_suite("bullet-hanoi", "PyBullet Hanoi (physics), built-in domain",
             {"PyBullet Hanoi", "", "pddlgym/hanoi_operator_actions"});
  add("kitchen", "the kitchen world's built-in examples (it has no data format)",
      WorldSuite("kitchen", std::nullopt, "Kitchen"));
  data_suite("viplan-blocks", "ViPlan Blocksworld, every split",
             {"ViPlan Blocksworld (%s)", "viplan/blocksworld/domain.pddl",
              "viplan/blocksworld/problems", true});
  data_suite("viplan-household", "ViPlan Household, every split",
             {"ViPlan Household (%s)", "viplan/household/domain.pddl", "viplan/household", true});
  return r;
}

// The entries in report order.
std::vector<const SuiteEntry*> InReportOrder() {
  std::vector<const SuiteEntry*> out;
  for (const SuiteEntry& e : SuiteRegistry().entries()) out.push_back(&e);
  std::sort(out.begin(), out.end(), [](const SuiteEntry* a, const SuiteEntry* b) {
    return a->report_rank < b->report_rank;
  });
  return out;
}

}  // namespace

const RegistryOf<SuiteEntry>& SuiteRegistry() {
  static const RegistryOf<SuiteEntry>* const registry =
      new RegistryOf<SuiteEntry>(MakeSuiteRegistry());
  return *registry;
}

std::vector<std::string> SuiteNames() {
  std::vector<std::string> names;
  for (const SuiteEntry* e : InReportOrder()) names.push_back(e->name);
  return names;
}

std::string SuiteListing() {
  size_t width = 0;
  for (const SuiteEntry& e : SuiteRegistry().entries()) width = std::max(width, e.name.size());
  std::string out;
  for (const SuiteEntry* e : InReportOrder()) {
    absl::StrAppend(&out, "  ", e->name, std::string(width - e->name.size() + 2, ' '), e->doc,
                    "\n");
  }
  return out;
}

absl::StatusOr<std::vector<Instance>> ProdgInstances(const std::string& prodg_dir,
                                                     int max_per_domain) {
  std::vector<Instance> out;
  const std::pair<const char*, const char*> domains[] = {
      {"blocksworld", "ProDG Blocks"}, {"cooking", "ProDG Cooking"}, {"hanoi", "ProDG Hanoi"}};
  for (const auto& [folder, group] : domains) {
    const fs::path root = fs::path(prodg_dir) / folder;
    SYM_ASSIGN_OR_RETURN(std::string domain_text, ReadFile((root / "domain.pddl").string()));
    SYM_ASSIGN_OR_RETURN(pddl::Domain domain, pddl::ParseDomain(domain_text, "domain"));
    SYM_ASSIGN_OR_RETURN(std::vector<fs::path> files, PddlFiles(root / "problems"));
    int count = 0;
    for (const fs::path& f : files) {
      if (max_per_domain > 0 && count++ >= max_per_domain) break;
      const std::string stem = f.stem().string();
      SYM_ASSIGN_OR_RETURN(std::string problem_text, ReadFile(f.string()));
      absl::StatusOr<pddl::Problem> problem = pddl::ParseProblem(problem_text, domain, f.string());
      if (!problem.ok()) return problem.status();
      std::optional<std::vector<Atom>> goal = problem->GoalLiterals();
      if (!goal) {
        return absl::InvalidArgumentError(
            absl::StrCat(f.string(), ": the goal is not a conjunction of literals"));
      }
      Instance instance;
      instance.suite = "prodg";
      instance.group = group;
      instance.name = absl::StrCat(folder, "/", stem);
      instance.spec = TaskSpec{"pddl", domain_text, problem_text, ""};
      instance.engine = "astar";
      Observation observation;
      SYM_ASSIGN_OR_RETURN(observation.image,
                           ReadFile((root / "observations" / (stem + ".jpg")).string()));
      observation.mime_type = "image/jpeg";
      GroundTruth truth;
      truth.objects = problem->objects;
      truth.atoms = problem->init;
      truth.goal = *goal;
      SYM_ASSIGN_OR_RETURN(std::string instruction,
                           ReadFile((root / "instructions" / (stem + ".txt")).string()));
      instance.goal_text = std::string(absl::StripAsciiWhitespace(instruction));
      truth.goal_text = instance.goal_text;  // the goal is what this instruction means
      observation.truth = std::move(truth);
      instance.observation = std::move(observation);
      out.push_back(std::move(instance));
    }
  }
  return out;
}

absl::StatusOr<std::vector<Instance>> BuildSuite(const std::string& name,
                                                 const SuiteOptions& options,
                                                 const sim::WorldRegistry& registry) {
  return SuiteRegistry().Create(name, {}, options, registry);
}

}  // namespace symbolizer::eval
