// `symbolizer ground`: grounds one observation (an image or a text file) of a PDDL domain into
// typed objects and atoms, and an optional instruction into goal literals, with a VLM
// (core/grounding/vlm). The logic is a plain function over GroundRequest so tests can call it
// without the flag machinery; RunGroundCommand reads the shared CLI flags (--domain --format
// --deadline), the grounder's --vlm_* flags and this command's own, with the short spellings of
// the issue (--image --text --instruction --examples --num-examples --provider --base-url
// --model ...; '-' and '_' are interchangeable in flag names).
#ifndef SYMBOLIZER_CLIENT_CLI_GROUND_COMMAND_H_
#define SYMBOLIZER_CLIENT_CLI_GROUND_COMMAND_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/grounding/grounder.h"
#include "core/grounding/grounder_config.h"
#include "core/grounding/vlm/vlm_grounder.h"
#include "core/util/deadline.h"

namespace symbolizer::cli {

struct GroundRequest {
  std::string domain_path;
  std::string image_path;  // exactly one of image_path / text_path
  std::string text_path;
  std::string instruction;  // goal sentence; empty: no goal grounding
  VlmConfig vlm;
};

struct GroundResult {
  std::vector<Object> objects;
  std::vector<Atom> atoms;
  std::vector<Atom> goal;
  GroundingUsage usage;
  std::vector<std::string> diagnostics;
};

// INVALID_ARGUMENT / NOT_FOUND for bad files and settings, else whatever grounding returned.
// The observation's file stem is never used as an in-context example (ProDG: "problem3").
absl::StatusOr<GroundResult> RunGround(const GroundRequest& request, const Deadline& deadline,
                                       VlmGrounderOptions options = {});

// "json": {"objects":[{"name","type"}],"atoms":["(on a b)"],"goal":["(not (clear c))"],
// "usage":{...},"diagnostics":[...]}; "text": one section per part.
std::string FormatGroundResult(const GroundResult& result, absl::string_view format);

// Rewrites "--num-examples=3" to "--vlm_num_examples=3" and so on (names only, not values).
std::vector<std::string> CanonicalGroundArgs(const std::vector<std::string>& args);

// The subcommand entry point: 0 on success; 2 with the reason on stderr on any failure.
int RunGroundCommand(int argc, char** argv);

}  // namespace symbolizer::cli

#endif  // SYMBOLIZER_CLIENT_CLI_GROUND_COMMAND_H_
