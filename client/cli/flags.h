// Flags shared by the `symbolizer` subcommands, defined once here so every command (plan,
// render, ground, eval, ...) reads the same names: ABSL_DECLARE_FLAG them from this header.
// Also the helpers that turn them into core values.
#ifndef SYMBOLIZER_CLIENT_CLI_FLAGS_H_
#define SYMBOLIZER_CLIENT_CLI_FLAGS_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/flags/declare.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "client/channel.h"
#include "core/search/search.h"
#include "core/util/deadline.h"

ABSL_DECLARE_FLAG(std::string, domain);         // PDDL domain file
ABSL_DECLARE_FLAG(std::string, problem);        // PDDL problem file
ABSL_DECLARE_FLAG(std::string, world);          // world name (default "pddl")
ABSL_DECLARE_FLAG(std::string, world_options);  // world options as JSON
ABSL_DECLARE_FLAG(std::string, format);         // "text" or "json"
ABSL_DECLARE_FLAG(std::string, planner);        // planner service address; empty: embedded
ABSL_DECLARE_FLAG(std::string, engine);         // search engine name
ABSL_DECLARE_FLAG(std::vector<std::string>, engine_options);  // key=value,...
ABSL_DECLARE_FLAG(std::vector<std::string>, sim);             // simulator service address(es)
ABSL_DECLARE_FLAG(std::string, grounder);                     // grounding service address
ABSL_DECLARE_FLAG(std::string, goal);         // goal text (grounded by the grounder)
ABSL_DECLARE_FLAG(bool, ground_observation);  // ground the problem's rendered view
ABSL_DECLARE_FLAG(int64_t, max_expansions);
ABSL_DECLARE_FLAG(int64_t, max_generated);
ABSL_DECLARE_FLAG(int64_t, max_successor_calls);
ABSL_DECLARE_FLAG(int64_t, max_memory_mb);
ABSL_DECLARE_FLAG(double, time_limit);  // search seconds; 0: none
ABSL_DECLARE_FLAG(double, deadline);    // seconds for the whole call; 0: none
ABSL_DECLARE_FLAG(bool, progress);      // every progress event to stderr
ABSL_DECLARE_FLAG(std::string, out);    // output file (render, eval, ...)

namespace symbolizer::cli {

// --max_expansions, --max_generated, --max_successor_calls, --max_memory_mb, --time_limit.
Budget BudgetFromFlags();
// --deadline.
Deadline DeadlineFromFlags();
// --engine_options key=value,... INVALID_ARGUMENT for an entry without '='.
absl::StatusOr<EngineOptions> EngineOptionsFromFlags();
// Replaces the PDDL parser's source labels ("domain:3:7:", "problem:1:2:") in `message` with the
// real file paths, so errors point at the user's files.
std::string WithFilePaths(std::string message, const std::string& domain_path,
                          const std::string& problem_path);
// The TLS / token flags (--tls, --tls_ca, --tls_cert, --tls_key, --tls_server_name,
// --auth_token_file) as a channel security, its files read; INVALID_ARGUMENT as
// client::LoadChannelSecurity.
absl::StatusOr<client::ChannelSecurity> ChannelSecurityFromFlags();
// main loads the flags' security once, before the command runs, and hands it over here: every
// channel ChannelTo opens is secured by it, without reading the files again.
void UseChannelSecurity(client::ChannelSecurity security);
// A channel to a running service, secured as UseChannelSecurity was given (before that: TLS
// with the system roots, which fails closed against a plaintext or privately certified server).
std::shared_ptr<grpc::Channel> ChannelTo(const std::string& address);
// Parses `--name=value`, `--name value`, `--flag`/`--noflag` (bools) into the registered absl
// flags and returns the positional arguments (argv[0] excluded). A repeated --sim accumulates.
// Unlike absl::ParseCommandLine it never exits: INVALID_ARGUMENT for an unknown flag or a bad
// value, so commands can exit with code 2. `--help` sets *help (and stops parsing).
absl::StatusOr<std::vector<std::string>> ParseCommandFlags(int argc, char** argv, bool* help);
// ParseCommandFlags plus what every command checks: --help prints `usage` (exit code 0); a
// parse error, a stray positional argument or a --format outside `formats` prints the reason
// and the usage on stderr (2). -1: go on.
int ParseCommandOrExit(int argc, char** argv, absl::string_view command, absl::string_view usage,
                       const std::vector<std::string>& formats = {"text", "json"});
// "a|b|c": the names a registry holds, for usage lines.
std::string Alternatives(const std::vector<std::string>& names);

}  // namespace symbolizer::cli

#endif  // SYMBOLIZER_CLIENT_CLI_FLAGS_H_
