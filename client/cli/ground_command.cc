#include "client/cli/ground_command.h"

#include <filesystem>
#include <iostream>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/strip.h"
#include "core/grounding/grounder_config.h"
#include "core/pddl/pddl.h"
#include "core/util/file_io.h"
#include "core/util/status_macros.h"
#include "nlohmann/json.hpp"

#ifndef SYMBOLIZER_GROUND_COMMAND_LOGIC_ONLY
#include "absl/flags/flag.h"
#include "client/cli/flags.h"
#include "core/grounding/vlm/provider.h"
#include "server/grounding/grounder_flags.h"

ABSL_FLAG(std::string, ground_image, "", "ground: observation image file (PNG or JPEG)");
ABSL_FLAG(std::string, ground_text, "", "ground: observation text file");
ABSL_FLAG(std::string, ground_instruction, "", "ground: goal instruction to ground (optional)");
#endif

namespace symbolizer::cli {
namespace {

using json = nlohmann::json;

std::vector<std::string> AtomStrings(const std::vector<Atom>& atoms) {
  std::vector<std::string> out;
  for (const Atom& a : atoms) out.push_back(a.ToString());
  return out;
}

}  // namespace

absl::StatusOr<GroundResult> RunGround(const GroundRequest& request, const Deadline& deadline,
                                       VlmGrounderOptions options) {
  if (request.domain_path.empty()) return absl::InvalidArgumentError("--domain is required");
  if (request.image_path.empty() == request.text_path.empty()) {
    return absl::InvalidArgumentError("give exactly one of --image and --text");
  }
  SYM_ASSIGN_OR_RETURN(std::string domain_text, ReadTextFile(request.domain_path, "domain"));
  SYM_ASSIGN_OR_RETURN(pddl::Domain domain, pddl::ParseDomain(domain_text, request.domain_path));
  Vocabulary vocabulary = domain.vocabulary();
  Observation observation;
  std::string observation_path =
      request.image_path.empty() ? request.text_path : request.image_path;
  if (!request.image_path.empty()) {
    SYM_ASSIGN_OR_RETURN(observation.image, ReadFile(request.image_path, "image"));
    if (observation.image.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("image file '", request.image_path, "' is empty"));
    }
  } else {
    SYM_ASSIGN_OR_RETURN(observation.text, ReadFile(request.text_path, "text"));
    if (absl::StripAsciiWhitespace(observation.text).empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("text file '", request.text_path, "' is empty"));
    }
  }
  if (options.exclude_problem.empty()) {
    options.exclude_problem = std::filesystem::path(observation_path).stem().string();
  }
  SYM_ASSIGN_OR_RETURN(std::unique_ptr<Grounder> grounder,
                       MakeVlmGrounder(request.vlm, std::move(options)));
  SYM_ASSIGN_OR_RETURN(GroundedState state,
                       grounder->GroundState(vocabulary, observation, deadline));
  GroundResult result;
  result.objects = std::move(state.objects);
  result.atoms = std::move(state.atoms);
  result.usage = state.usage;
  result.diagnostics = std::move(state.diagnostics);
  std::string instruction(absl::StripAsciiWhitespace(request.instruction));
  if (!instruction.empty()) {
    SYM_ASSIGN_OR_RETURN(
        GroundedGoal goal,
        grounder->GroundGoal(vocabulary, result.objects, instruction, observation, deadline));
    result.goal = std::move(goal.literals);
    result.usage.vlm_calls += goal.usage.vlm_calls;
    result.usage.cache_hits += goal.usage.cache_hits;
    result.usage.prompt_tokens += goal.usage.prompt_tokens;
    result.usage.completion_tokens += goal.usage.completion_tokens;
    for (std::string& d : goal.diagnostics) result.diagnostics.push_back(std::move(d));
  }
  return result;
}

std::string FormatGroundResult(const GroundResult& result, absl::string_view format) {
  if (format == "json") {
    json objects = json::array();
    for (const Object& o : result.objects) objects.push_back({{"name", o.name}, {"type", o.type}});
    json out = {{"objects", objects},
                {"atoms", AtomStrings(result.atoms)},
                {"goal", AtomStrings(result.goal)},
                {"usage",
                 {{"vlm_calls", result.usage.vlm_calls},
                  {"cache_hits", result.usage.cache_hits},
                  {"prompt_tokens", result.usage.prompt_tokens},
                  {"completion_tokens", result.usage.completion_tokens}}},
                {"diagnostics", result.diagnostics}};
    return out.dump(2) + "\n";
  }
  std::vector<std::string> objects;
  for (const Object& o : result.objects) objects.push_back(absl::StrCat(o.name, " - ", o.type));
  std::string out = absl::StrCat("objects: ", absl::StrJoin(objects, ", "), "\natoms:\n");
  for (const std::string& a : AtomStrings(result.atoms)) absl::StrAppend(&out, "  ", a, "\n");
  absl::StrAppend(&out, "goal:\n");
  for (const std::string& a : AtomStrings(result.goal)) absl::StrAppend(&out, "  ", a, "\n");
  for (const std::string& d : result.diagnostics) absl::StrAppend(&out, "note: ", d, "\n");
  absl::StrAppend(
      &out, "vlm calls: ", result.usage.vlm_calls, ", cache hits: ", result.usage.cache_hits,
      ", tokens: ", result.usage.prompt_tokens, " in / ", result.usage.completion_tokens, " out\n");
  return out;
}

std::vector<std::string> CanonicalGroundArgs(const std::vector<std::string>& args) {
  // Short spellings of the command line -> the registered flag names (and the VLM
  // settings' short spellings, shared with symbolizer-eval).
  constexpr std::pair<absl::string_view, absl::string_view> kAliases[] = {
      {"image", "ground_image"},
      {"text", "ground_text"},
      {"instruction", "ground_instruction"},
      {"seed", "vlm_seed"}};
  std::vector<std::string> out;
  bool positional_only = false;
  for (const std::string& arg : args) {
    if (positional_only || arg == "--" || arg.size() < 3 || arg[0] != '-' || arg[1] != '-') {
      positional_only = positional_only || arg == "--";
      out.push_back(arg);
      continue;
    }
    size_t eq = arg.find('=');
    std::string name = arg.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
    for (char& c : name) {
      if (c == '-') c = '_';
    }
    for (const auto& [alias, flag] : kAliases) {
      if (name == alias) name = std::string(flag);
    }
    if (absl::string_view vlm = VlmFlagForShortName(name); !vlm.empty()) {
      name = std::string(vlm);
    }
    out.push_back(absl::StrCat("--", name, eq == std::string::npos ? "" : arg.substr(eq)));
  }
  return out;
}

#ifndef SYMBOLIZER_GROUND_COMMAND_LOGIC_ONLY
namespace {

std::string Usage() {
  return absl::StrCat(
      "usage: symbolizer ground --domain FILE (--image FILE | --text FILE) [--instruction TEXT]\n"
      "         --provider ",
      Alternatives(vlm::ProviderRegistry().Names()),
      "\n         --base-url URL --model NAME\n"
      "         [--examples DIR --num-examples K] [--format text|json] [--deadline SECONDS]\n"
      "         [--temperature T --seed S --timeout SECONDS --max-tokens N --max-retries N]\n"
      "         [--api-key-env VAR | --api-key-file FILE] [--cache-dir DIR --cache-mode "
      "record|replay]\n"
      "The API key comes from the provider's variable by default (`symbolizer providers`).\n");
}

}  // namespace

int RunGroundCommand(int argc, char** argv) {
  std::vector<std::string> args = CanonicalGroundArgs(std::vector<std::string>(argv, argv + argc));
  std::vector<char*> raw;
  for (std::string& a : args) raw.push_back(a.data());
  if (int code = ParseCommandOrExit(static_cast<int>(raw.size()), raw.data(), "ground", Usage());
      code >= 0) {
    return code;
  }
  const std::string format = absl::GetFlag(FLAGS_format);
  GroundRequest request;
  request.domain_path = absl::GetFlag(FLAGS_domain);
  request.image_path = absl::GetFlag(FLAGS_ground_image);
  request.text_path = absl::GetFlag(FLAGS_ground_text);
  request.instruction = absl::GetFlag(FLAGS_ground_instruction);
  if (request.instruction.empty()) request.instruction = absl::GetFlag(FLAGS_goal);
  request.vlm = server::GrounderConfigFromFlags().vlm;
  absl::StatusOr<GroundResult> result = RunGround(request, DeadlineFromFlags());
  if (!result.ok()) {
    std::cerr << "symbolizer ground: " << absl::StatusCodeToString(result.status().code()) << ": "
              << result.status().message() << "\n";
    return 2;
  }
  std::cout << FormatGroundResult(*result, format);
  return 0;
}
#endif

}  // namespace symbolizer::cli
