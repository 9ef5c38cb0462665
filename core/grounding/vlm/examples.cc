#include "core/grounding/vlm/examples.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <random>

#include "absl/strings/escaping.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "core/grounding/vlm/image.h"
#include "core/grounding/vlm/reply_cache.h"
#include "core/pddl/pddl.h"
#include "core/util/file_io.h"
#include "core/util/status_macros.h"

namespace symbolizer::vlm {
namespace {

namespace fs = std::filesystem;

// "problem10" after "problem9": compare the trailing number when both stems have one.
bool NaturalLess(const std::string& a, const std::string& b) {
  auto split = [](const std::string& s) {
    size_t i = s.size();
    while (i > 0 && std::isdigit(static_cast<unsigned char>(s[i - 1]))) --i;
    int64_t n = -1;
    if (i < s.size() && !absl::SimpleAtoi(s.substr(i), &n)) n = -1;
    return std::make_pair(s.substr(0, i), n);
  };
  return split(a) < split(b);
}

}  // namespace

absl::StatusOr<ExampleSet> LoadExamples(const std::string& dir, int max_image_side) {
  fs::path root(dir);
  std::error_code ec;
  if (!fs::is_directory(root, ec)) {
    return absl::NotFoundError(absl::StrCat("examples folder ", dir, " does not exist"));
  }
  SYM_ASSIGN_OR_RETURN(std::string domain_text, ReadFile((root / "domain.pddl").string()));
  SYM_ASSIGN_OR_RETURN(pddl::Domain domain,
                       pddl::ParseDomain(domain_text, (root / "domain.pddl").string()));
  ExampleSet set;
  set.domain_name = domain.name;
  if (!fs::is_directory(root / "problems", ec)) {
    return absl::NotFoundError(absl::StrCat("examples folder ", dir, " has no problems/"));
  }
  std::vector<fs::path> problems;
  for (const fs::directory_entry& e : fs::directory_iterator(root / "problems", ec)) {
    if (e.path().extension() == ".pddl") problems.push_back(e.path());
  }
  for (const fs::path& path : problems) {
    std::string stem = path.stem().string();
    Example ex;
    ex.problem_name = stem;
    bool have_observation = false;
    for (const char* ext : {".jpg", ".jpeg", ".png"}) {
      fs::path image = root / "observations" / (stem + ext);
      if (!fs::exists(image, ec)) continue;
      SYM_ASSIGN_OR_RETURN(std::string bytes, ReadFile(image.string()));
      absl::StatusOr<PreparedImage> prepared = PrepareImage(bytes, max_image_side);
      if (!prepared.ok()) {
        return absl::InvalidArgumentError(
            absl::StrCat(image.string(), ": ", prepared.status().message()));
      }
      ex.image = std::move(prepared->bytes);
      ex.mime_type = prepared->mime_type;
      ex.image_base64 = absl::Base64Escape(ex.image);
      ex.image_sha256 = Sha256Hex(bytes);
      have_observation = true;
      break;
    }
    if (!have_observation) {
      fs::path text = root / "observations" / (stem + ".txt");
      if (fs::exists(text, ec)) {
        SYM_ASSIGN_OR_RETURN(ex.text, ReadFile(text.string()));
        have_observation = true;
      }
    }
    if (!have_observation) continue;  // a problem without an observation is no example
    fs::path instruction = root / "instructions" / (stem + ".txt");
    if (fs::exists(instruction, ec)) {
      SYM_ASSIGN_OR_RETURN(std::string text, ReadFile(instruction.string()));
      ex.instruction = std::string(absl::StripAsciiWhitespace(text));
    }
    SYM_ASSIGN_OR_RETURN(std::string problem_text, ReadFile(path.string()));
    SYM_ASSIGN_OR_RETURN(pddl::Problem problem,
                         pddl::ParseProblem(problem_text, domain, path.string()));
    for (const Object& o : problem.objects) {
      bool constant = std::any_of(domain.constants.begin(), domain.constants.end(),
                                  [&](const Object& c) { return c.name == o.name; });
      if (!constant) ex.objects.push_back(o);
    }
    ex.atoms = problem.init;
    if (std::optional<std::vector<Atom>> goal = problem.GoalLiterals()) ex.goal = *goal;
    set.examples.push_back(std::move(ex));
  }
  std::sort(set.examples.begin(), set.examples.end(), [](const Example& a, const Example& b) {
    return NaturalLess(a.problem_name, b.problem_name);
  });
  return set;
}

std::vector<const Example*> SelectExamples(const ExampleSet& set, int k, const Observation& query,
                                           absl::string_view exclude_problem, uint64_t seed,
                                           bool need_instruction) {
  std::vector<const Example*> pool;
  if (k <= 0) return pool;
  std::string query_sha = query.has_image() ? Sha256Hex(query.image) : "";
  for (const Example& ex : set.examples) {
    if (!exclude_problem.empty() && ex.problem_name == exclude_problem) continue;
    if (!query_sha.empty() && ex.image_sha256 == query_sha) continue;
    if (!query.text.empty() && ex.text == query.text) continue;
    if (need_instruction && (ex.instruction.empty() || ex.goal.empty())) continue;
    pool.push_back(&ex);
  }
  // Seeded by the query's content too, so different queries see different examples, and the
  // same query the same ones (which also keeps the request, and so the cache key, stable).
  std::string digest = Sha256Hex(absl::StrCat(query_sha, "\n", query.text));
  uint64_t mix = 0;
  for (size_t i = 0; i < 16 && i < digest.size(); ++i) {
    mix = mix * 16 +
          static_cast<uint64_t>(std::isdigit(digest[i]) ? digest[i] - '0' : digest[i] - 'a' + 10);
  }
  std::mt19937_64 rng(seed ^ mix);
  // Fisher-Yates with our own index draws: std::shuffle's sequence differs between libraries.
  for (size_t i = pool.size(); i > 1; --i) {
    size_t j = static_cast<size_t>(rng() % i);
    std::swap(pool[i - 1], pool[j]);
  }
  if (pool.size() > static_cast<size_t>(k)) pool.resize(static_cast<size_t>(k));
  return pool;
}

}  // namespace symbolizer::vlm
