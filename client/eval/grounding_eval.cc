#include "client/eval/grounding_eval.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>
#include <system_error>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/strip.h"
#include "core/grounding/grounder_factory.h"
#include "core/pddl/pddl.h"
#include "core/util/file_io.h"
#include "core/util/status_macros.h"

#if SYMBOLIZER_HAVE_VLM
#include "core/grounding/vlm/vlm_grounder.h"
#endif

namespace symbolizer::eval {
namespace {

namespace fs = std::filesystem;

bool IsDomainFolder(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p / "domain.pddl", ec) && fs::is_directory(p / "problems", ec);
}

// problem2 before problem10.
std::pair<std::string, long> NaturalKey(const std::string& stem) {
  size_t digits = stem.size();
  while (digits > 0 && std::isdigit(static_cast<unsigned char>(stem[digits - 1]))) --digits;
  const long number = digits < stem.size() ? std::stol(stem.substr(digits)) : -1;
  return {stem.substr(0, digits), number};
}

absl::StatusOr<GroundingDomain> LoadDomainFolder(const fs::path& root, int max_cases) {
  GroundingDomain d;
  d.name = root.filename().string();
  d.dir = root.string();
  const std::string domain_path = (root / "domain.pddl").string();
  SYM_ASSIGN_OR_RETURN(std::string domain_text, ReadFile(domain_path));
  SYM_ASSIGN_OR_RETURN(pddl::Domain domain, pddl::ParseDomain(domain_text, domain_path));
  d.vocabulary = domain.vocabulary();
  std::vector<fs::path> problems;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(root / "problems", ec)) {
    if (e.is_regular_file() && e.path().extension() == ".pddl") problems.push_back(e.path());
  }
  std::sort(problems.begin(), problems.end(), [](const fs::path& a, const fs::path& b) {
    return NaturalKey(a.stem().string()) < NaturalKey(b.stem().string());
  });
  for (const fs::path& path : problems) {
    if (max_cases > 0 && static_cast<int>(d.cases.size()) >= max_cases) break;
    GroundingCase c;
    c.stem = path.stem().string();
    bool observed = false;
    for (const char* ext : {".jpg", ".jpeg", ".png"}) {
      const fs::path image = root / "observations" / (c.stem + ext);
      if (!fs::exists(image, ec)) continue;
      SYM_ASSIGN_OR_RETURN(c.observation.image, ReadFile(image.string()));
      c.observation.mime_type = std::string(ext) == ".png" ? "image/png" : "image/jpeg";
      observed = true;
      break;
    }
    const fs::path text = root / "observations" / (c.stem + ".txt");
    if (!observed && fs::exists(text, ec)) {
      SYM_ASSIGN_OR_RETURN(c.observation.text, ReadFile(text.string()));
      observed = true;
    }
    if (!observed) continue;  // a problem without an observation is not an instance
    const fs::path instruction = root / "instructions" / (c.stem + ".txt");
    if (fs::exists(instruction, ec)) {
      SYM_ASSIGN_OR_RETURN(std::string t, ReadFile(instruction.string()));
      c.instruction = std::string(absl::StripAsciiWhitespace(t));
    }
    SYM_ASSIGN_OR_RETURN(std::string problem_text, ReadFile(path.string()));
    SYM_ASSIGN_OR_RETURN(pddl::Problem problem,
                         pddl::ParseProblem(problem_text, domain, path.string()));
    GroundTruth truth;
    for (const Object& o : problem.objects) {
      const bool constant = std::any_of(domain.constants.begin(), domain.constants.end(),
                                        [&](const Object& k) { return k.name == o.name; });
      if (!constant) truth.objects.push_back(o);
    }
    truth.atoms = problem.init;
    if (std::optional<std::vector<Atom>> goal = problem.GoalLiterals()) truth.goal = *goal;
    truth.goal_text = c.instruction;  // the goal is what the instruction means
    c.observation.truth = std::move(truth);
    d.cases.push_back(std::move(c));
  }
  return d;
}

// The grounder for one instance: one shared backend for oracle / noisy; for a VLM a fresh one
// told which problem is the query's own (never an in-context example).
class GrounderSource {
 public:
  static absl::StatusOr<GrounderSource> Make(const GrounderConfig& config) {
    GrounderSource source;
    source.config_ = config;
    if (config.backend != "vlm") {
      SYM_ASSIGN_OR_RETURN(source.shared_, MakeGrounder(config));
    }
    return source;
  }

  absl::StatusOr<Grounder*> For(const GroundingDomain& domain, const GroundingCase& c) {
    if (shared_ != nullptr) return shared_.get();
#if SYMBOLIZER_HAVE_VLM
    VlmConfig vlm = config_.vlm;
    if (vlm.num_examples > 0 && vlm.examples_dir.empty()) vlm.examples_dir = domain.dir;
    VlmGrounderOptions options;
    options.exclude_problem = c.stem;
    SYM_ASSIGN_OR_RETURN(per_instance_, MakeVlmGrounder(vlm, std::move(options)));
    return per_instance_.get();
#else
    (void)domain;
    (void)c;
    return absl::UnimplementedError("this build has no VLM grounding backend (core/grounding/vlm)");
#endif
  }

 private:
  GrounderConfig config_;
  std::unique_ptr<Grounder> shared_;
  std::unique_ptr<Grounder> per_instance_;
};

// Grounding errors that no other instance will escape either: stop rather than score empties.
bool IsConfigurationError(const absl::Status& s) {
  return absl::IsUnauthenticated(s) || absl::IsPermissionDenied(s) || absl::IsInvalidArgument(s) ||
         absl::IsUnimplemented(s);
}

}  // namespace

absl::StatusOr<std::vector<GroundingDomain>> LoadGroundingData(const std::string& dir,
                                                               const std::vector<std::string>& only,
                                                               int max_per_domain) {
  fs::path root(dir);
  std::error_code ec;
  if (!fs::is_directory(root, ec)) {
    return absl::NotFoundError(absl::StrCat("grounding data folder ", dir, " does not exist"));
  }
  std::vector<fs::path> folders;
  if (IsDomainFolder(root)) {
    folders.push_back(root);
  } else {
    if (fs::is_directory(root / "prodg", ec)) root /= "prodg";  // the shared data folder
    for (const fs::directory_entry& e : fs::directory_iterator(root, ec)) {
      if (e.is_directory() && IsDomainFolder(e.path())) folders.push_back(e.path());
    }
    std::sort(folders.begin(), folders.end());
  }
  std::vector<GroundingDomain> out;
  for (const fs::path& f : folders) {
    if (!only.empty() && std::find(only.begin(), only.end(), f.filename().string()) == only.end()) {
      continue;
    }
    SYM_ASSIGN_OR_RETURN(GroundingDomain d, LoadDomainFolder(f, max_per_domain));
    if (!d.cases.empty()) out.push_back(std::move(d));
  }
  if (out.empty()) {
    return absl::NotFoundError(absl::StrCat(
        "no domain folder in ProDG layout (domain.pddl, problems/, observations/) under ", dir,
        only.empty() ? "" : " with the requested names"));
  }
  return out;
}

absl::StatusOr<GroundingEvalResult> RunGroundingEval(const std::vector<GroundingDomain>& data,
                                                     const GroundingEvalConfig& config) {
  SYM_ASSIGN_OR_RETURN(GrounderSource source, GrounderSource::Make(config.grounder));
  GroundingEvalResult result;
  std::vector<InstanceScore> scores;
  for (const GroundingDomain& domain : data) {
    for (const GroundingCase& c : domain.cases) {
      const Deadline deadline = config.instance_deadline_seconds > 0
                                    ? Deadline::In(absl::Seconds(config.instance_deadline_seconds))
                                    : Deadline::Infinite();
      const GroundTruth& truth = *c.observation.truth;
      GroundingSample sample;
      sample.domain = domain.name;
      sample.instance = c.stem;
      sample.truth_objects = truth.objects;
      sample.truth_atoms = truth.atoms;
      // A VLM grounds the goal from the instruction; the oracle reads it from the truth.
      const bool vlm = config.grounder.backend == "vlm";
      sample.has_goal = !truth.goal.empty() && (!vlm || !c.instruction.empty());
      sample.truth_goal = truth.goal;
      GroundingInstanceResult r;
      // A grounder that cannot be built (settings, key, examples) fails every instance alike.
      absl::StatusOr<Grounder*> made = source.For(domain, c);
      if (!made.ok()) return made.status();
      Grounder* grounder = *made;
      absl::Status status = [&]() -> absl::Status {
        SYM_ASSIGN_OR_RETURN(GroundedState state,
                             grounder->GroundState(domain.vocabulary, c.observation, deadline));
        sample.objects = domain.vocabulary.WithoutConstants(state.objects);
        sample.atoms = state.atoms;
        r.usage += state.usage;
        r.diagnostics = std::move(state.diagnostics);
        if (!sample.has_goal) return absl::OkStatus();
        SYM_ASSIGN_OR_RETURN(GroundedGoal goal,
                             grounder->GroundGoal(domain.vocabulary, state.objects, c.instruction,
                                                  c.observation, deadline));
        sample.goal = std::move(goal.literals);
        r.usage += goal.usage;
        for (std::string& d : goal.diagnostics) r.diagnostics.push_back(std::move(d));
        return absl::OkStatus();
      }();
      if (!status.ok()) {
        if (IsConfigurationError(status)) {
          return absl::Status(status.code(),
                              absl::StrCat(domain.name, "/", c.stem, ": ", status.message()));
        }
        r.error = absl::StrCat(absl::StatusCodeToString(status.code()), ": ", status.message());
        ++result.errors;
      }
      r.score = ScoreSample(sample);
      result.usage += r.usage;
      scores.push_back(r.score);
      result.instances.push_back(std::move(r));
    }
  }
  result.summaries = SummarizeByDomain(scores);
  return result;
}

std::string GroundingEvalMarkdown(const GroundingEvalResult& result, const RunInfo& info) {
  std::string out = "# Symbolizer grounding evaluation\n\n";
  absl::StrAppend(&out, "Command: `", info.command, "`\n\nConfiguration: `",
                  info.configuration.dump(), "`\n\nVersions: `", Versions().dump(), "`\n\n");
  absl::StrAppendFormat(&out, "Wall time: %.1f s\n\n", info.wall_seconds);
  absl::StrAppend(&out,
                  "Per-instance F1 averaged per domain (macro); strict: exact names, types, "
                  "argument order and negation; lenient: the paper's variant (lower-cased, a true "
                  "atom counts as recalled when a permutation of its arguments was predicted).\n\n",
                  GroundingMarkdownTable(result.summaries),
                  GroundingPaperMarkdown(result.summaries));
  absl::StrAppend(
      &out, "\nVLM calls: ", result.usage.vlm_calls, ", cache hits: ", result.usage.cache_hits,
      ", tokens: ", result.usage.prompt_tokens, " in / ", result.usage.completion_tokens,
      " out. Instances that failed to ground (scored "
      "as empty): ",
      result.errors, "\n");
  for (const GroundingInstanceResult& r : result.instances) {
    if (!r.error.empty()) {
      absl::StrAppend(&out, "- ", r.score.domain, "/", r.score.instance, ": ", r.error, "\n");
    }
  }
  return out;
}

nlohmann::json GroundingEvalJson(const GroundingEvalResult& result, const RunInfo& info) {
  std::vector<InstanceScore> scores;
  for (const GroundingInstanceResult& r : result.instances) scores.push_back(r.score);
  nlohmann::json doc = GroundingReportJson(result.summaries, scores);
  for (size_t i = 0; i < result.instances.size(); ++i) {
    const GroundingInstanceResult& r = result.instances[i];
    nlohmann::json& item = doc["instances"][i];
    item["vlm_calls"] = r.usage.vlm_calls;
    item["error"] = r.error;
    item["diagnostics"] = r.diagnostics;
  }
  doc["usage"] = {{"vlm_calls", result.usage.vlm_calls},
                  {"cache_hits", result.usage.cache_hits},
                  {"prompt_tokens", result.usage.prompt_tokens},
                  {"completion_tokens", result.usage.completion_tokens}};
  doc["errors"] = result.errors;
  doc["command"] = info.command;
  doc["configuration"] = info.configuration;
  doc["wall_seconds"] = info.wall_seconds;
  return doc;
}

absl::Status WriteGroundingReport(const std::string& out_dir, const GroundingEvalResult& result,
                                  const RunInfo& info) {
  nlohmann::json doc = GroundingEvalJson(result, info);
  doc["versions"] = Versions();
  SYM_RETURN_IF_ERROR(MakeOutputFolder(out_dir));
  SYM_RETURN_IF_ERROR(WriteFile(out_dir + "/results.json", doc.dump(2) + "\n"));
  return WriteFile(out_dir + "/report.md", GroundingEvalMarkdown(result, info));
}

}  // namespace symbolizer::eval
