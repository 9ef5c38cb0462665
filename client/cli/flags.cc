#include "client/cli/flags.h"

#include <algorithm>
#include <cctype>
#include <iostream>
#include <optional>

#include "absl/flags/flag.h"
#include "absl/flags/reflection.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/time/time.h"
#include "core/util/command_line.h"

ABSL_FLAG(std::string, domain, "",
          "PDDL domain file (worlds: the world whose built-in domain to print)");
ABSL_FLAG(std::string, problem, "", "PDDL problem file");
ABSL_FLAG(std::string, world, "pddl", "world name (see `symbolizer worlds`)");
ABSL_FLAG(std::string, world_options, "", "world options as a JSON object");
ABSL_FLAG(std::string, format, "text", "output format: text or json");
ABSL_FLAG(std::string, planner, "",
          "planner service HOST:PORT; empty: run all three services in-process");
ABSL_FLAG(std::string, engine, symbolizer::kDefaultEngine,
          "search engine (see `symbolizer engines`; eval: default symbolizer, the paper's)");
ABSL_FLAG(std::vector<std::string>, engine_options, {},
          "engine options as key=value, comma separated (e.g. width=2)");
ABSL_FLAG(std::vector<std::string>, sim, {}, "simulator service HOST:PORT; repeat for replicas");
ABSL_FLAG(std::string, grounder, "", "grounding service HOST:PORT");
ABSL_FLAG(std::string, goal, "", "goal as text, grounded by the grounder (default: the problem's)");
ABSL_FLAG(bool, ground_observation, true,
          "ground the rendered initial state instead of reading the problem's init");
ABSL_FLAG(int64_t, max_expansions, 0, "expansion budget; 0: unlimited");
ABSL_FLAG(int64_t, max_generated, 0, "generated-states budget; 0: unlimited");
ABSL_FLAG(int64_t, max_successor_calls, 0, "successor-call budget; 0: unlimited");
ABSL_FLAG(double, time_limit, 0, "search time limit in seconds; 0: unlimited");
ABSL_FLAG(int64_t, max_memory_mb, 0,
          "memory budget of the search's own data structures in MiB; 0: unlimited");
ABSL_FLAG(double, deadline, 0, "deadline of the whole call in seconds; 0: none");
ABSL_FLAG(bool, progress, false,
          "plan: a progress line for every event the planner streams (default: see --help)");
ABSL_FLAG(std::string, out, "", "output file (render: FILE.png; other commands: see their help)");

// How every channel to a running service (--planner, --sim, --grounder) is secured.
ABSL_FLAG(std::string, tls_ca, "", "PEM CA bundle trusted for the services' certificates: TLS");
ABSL_FLAG(bool, tls, false, "TLS with the system's trusted CAs (when --tls_ca is not given)");
ABSL_FLAG(std::string, tls_cert, "", "PEM client certificate for servers that demand mutual TLS");
ABSL_FLAG(std::string, tls_key, "", "PEM private key of --tls_cert");
ABSL_FLAG(std::string, tls_server_name, "", "name expected in the server certificate");
ABSL_FLAG(std::string, auth_token_file, "", "file with the bearer token to send (needs TLS)");

namespace symbolizer::cli {

Budget BudgetFromFlags() {
  Budget budget;
  budget.max_expansions = absl::GetFlag(FLAGS_max_expansions);
  budget.max_generated = absl::GetFlag(FLAGS_max_generated);
  budget.max_successor_calls = absl::GetFlag(FLAGS_max_successor_calls);
  budget.max_memory_bytes = absl::GetFlag(FLAGS_max_memory_mb) * (int64_t{1} << 20);
  const double limit = absl::GetFlag(FLAGS_time_limit);
  budget.max_time = limit > 0 ? absl::Seconds(limit) : absl::InfiniteDuration();
  return budget;
}

Deadline DeadlineFromFlags() {
  const double seconds = absl::GetFlag(FLAGS_deadline);
  return seconds > 0 ? Deadline::In(absl::Seconds(seconds)) : Deadline::Infinite();
}

absl::StatusOr<EngineOptions> EngineOptionsFromFlags() {
  EngineOptions options;
  for (const std::string& entry : absl::GetFlag(FLAGS_engine_options)) {
    if (entry.empty()) continue;
    const size_t eq = entry.find('=');
    if (eq == std::string::npos || eq == 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("engine option '", entry, "' is not key=value"));
    }
    options[entry.substr(0, eq)] = entry.substr(eq + 1);
  }
  return options;
}

namespace {

// Replaces "<label>:<digits>:<digits>:" where the label starts the message or follows a space.
std::string ReplaceLabel(std::string message, const std::string& label, const std::string& path) {
  if (path.empty()) return message;
  const std::string needle = label + ":";
  size_t at = 0;
  while ((at = message.find(needle, at)) != std::string::npos) {
    const bool starts_word = at == 0 || message[at - 1] == ' ';
    size_t p = at + needle.size();
    size_t digits = 0;
    while (p < message.size() && std::isdigit(static_cast<unsigned char>(message[p])))
      ++p, ++digits;
    if (starts_word && digits > 0 && p < message.size() && message[p] == ':') {
      message.replace(at, label.size(), path);
      at += path.size();
    } else {
      at += needle.size();
    }
  }
  return message;
}

}  // namespace

std::string WithFilePaths(std::string message, const std::string& domain_path,
                          const std::string& problem_path) {
  message = ReplaceLabel(std::move(message), "domain", domain_path);
  return ReplaceLabel(std::move(message), "problem", problem_path);
}

absl::StatusOr<std::vector<std::string>> ParseCommandFlags(int argc, char** argv, bool* help) {
  std::vector<std::string> args =
      MergeRepeatedFlag(std::vector<std::string>(argv + std::min(argc, 1), argv + argc), "sim");
  std::vector<std::string> positional;
  *help = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--") {
      positional.insert(positional.end(), args.begin() + static_cast<long>(i) + 1, args.end());
      break;
    }
    if (arg.size() < 2 || arg[0] != '-') {
      positional.push_back(arg);
      continue;
    }
    std::string body = arg.substr(arg[1] == '-' ? 2 : 1);
    if (body == "help" || body == "h" || body == "helpfull") {
      *help = true;
      return positional;
    }
    std::string name = body;
    std::optional<std::string> value;
    if (size_t eq = body.find('='); eq != std::string::npos) {
      name = body.substr(0, eq);
      value = body.substr(eq + 1);
    }
    std::replace(name.begin(), name.end(), '-', '_');  // --picture-strip is --picture_strip
    absl::CommandLineFlag* flag = absl::FindCommandLineFlag(name);
    if (flag == nullptr && !value && name.rfind("no", 0) == 0) {
      absl::CommandLineFlag* negated = absl::FindCommandLineFlag(name.substr(2));
      if (negated != nullptr && negated->IsOfType<bool>()) {
        flag = negated;
        value = "false";
      }
    }
    if (flag == nullptr) return absl::InvalidArgumentError(absl::StrCat("unknown flag --", name));
    if (!value) {
      if (flag->IsOfType<bool>()) {
        value = "true";
      } else if (i + 1 < args.size()) {
        value = args[++i];
      } else {
        return absl::InvalidArgumentError(absl::StrCat("flag --", name, " needs a value"));
      }
    }
    std::string error;
    if (!flag->ParseFrom(*value, &error)) {
      return absl::InvalidArgumentError(
          absl::StrCat("bad value '", *value, "' for --", name, ": ", error));
    }
  }
  return positional;
}

int ParseCommandOrExit(int argc, char** argv, absl::string_view command, absl::string_view usage,
                       const std::vector<std::string>& formats) {
  bool help = false;
  absl::StatusOr<std::vector<std::string>> positional = ParseCommandFlags(argc, argv, &help);
  if (help) {
    std::cout << usage;
    return 0;
  }
  std::string error;
  if (!positional.ok()) {
    error = std::string(positional.status().message());
  } else if (!positional->empty()) {
    error = absl::StrCat("unexpected argument '", positional->front(), "'");
  } else if (const std::string format = absl::GetFlag(FLAGS_format);
             std::find(formats.begin(), formats.end(), format) == formats.end()) {
    error =
        absl::StrCat("--format must be ", absl::StrJoin(formats, " or "), ", not '", format, "'");
  }
  if (error.empty()) return -1;
  std::cerr << "symbolizer " << command << ": " << error << "\n" << usage;
  return 2;
}

std::string Alternatives(const std::vector<std::string>& names) {
  return absl::StrJoin(names, "|");
}

absl::StatusOr<client::ChannelSecurity> ChannelSecurityFromFlags() {
  client::ChannelSecurityFiles files;
  files.ca_file = absl::GetFlag(FLAGS_tls_ca);
  files.tls = absl::GetFlag(FLAGS_tls);
  files.cert_file = absl::GetFlag(FLAGS_tls_cert);
  files.key_file = absl::GetFlag(FLAGS_tls_key);
  files.server_name = absl::GetFlag(FLAGS_tls_server_name);
  files.token_file = absl::GetFlag(FLAGS_auth_token_file);
  return client::LoadChannelSecurity(files);
}

namespace {

// What main loaded; fails closed until then.
client::ChannelSecurity& LoadedChannelSecurity() {
  static client::ChannelSecurity* const security = [] {
    auto* fail_closed = new client::ChannelSecurity();
    fail_closed->tls = true;
    return fail_closed;
  }();
  return *security;
}

}  // namespace

void UseChannelSecurity(client::ChannelSecurity security) {
  LoadedChannelSecurity() = std::move(security);
}

std::shared_ptr<grpc::Channel> ChannelTo(const std::string& address) {
  return client::MakeChannel(address, LoadedChannelSecurity());
}

}  // namespace symbolizer::cli
