// `symbolizer render`: draws a world's observation of a problem's initial state, or of every
// state along a plan (one image per step plus a horizontal strip of all of them). The logic is
// a plain function over RenderRequest so tests can call it without the flag machinery;
// RunRenderCommand reads the shared CLI flags (--world --domain --problem --out) and this
// command's own (--plan --width --height).
#ifndef SYMBOLIZER_CLIENT_CLI_RENDER_COMMAND_H_
#define SYMBOLIZER_CLIENT_CLI_RENDER_COMMAND_H_

#include <ostream>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "sim/world/world.h"

namespace symbolizer::cli {

struct RenderRequest {
  std::string world;        // registered world name
  std::string domain_path;  // empty: the world's built-in domain
  std::string problem_path;
  std::string out_path;      // FILE.png / FILE.jpg (text worlds: any name; text is written)
  std::string plan_path;     // optional: one action per line, "(unstack a b)" form
  std::string options_json;  // world options
  int width = 0;             // 0: the world's default size
  int height = 0;
  // "text" (or empty): the observation; "pddl": the problem with the :init the world starts
  // from (viplan-household: the completed scene; other worlds: the problem as given).
  std::string format;
};

// Renders as requested and returns the paths written: without a plan, just out_path; with a
// plan, out_path's stem + "_stepNNN" + extension for the initial state and after each action,
// then the strip at out_path itself. With format "pddl", just out_path (no plan allowed).
// INVALID_ARGUMENT for unreadable files, a bad plan line (with its line number), an action that
// does not apply or an unknown format; NOT_FOUND for an unknown world.
absl::StatusOr<std::vector<std::string>> RunRender(const sim::WorldRegistry& registry,
                                                   const RenderRequest& request);

// The subcommand entry point (after flag parsing): 0 on success, 1 on error (message on
// stderr), 2 for usage errors.
int RunRenderCommand(int argc, char** argv);

}  // namespace symbolizer::cli

#endif  // SYMBOLIZER_CLIENT_CLI_RENDER_COMMAND_H_
