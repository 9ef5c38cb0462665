#include "server/planner/upstream_health.h"

#include <algorithm>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "grpc_health/v1/health.grpc.pb.h"

namespace symbolizer::server {
namespace {

// What a failed health check says, in a reader's words where gRPC's are a chain of layers
// ("failed to connect to all addresses; last error: UNKNOWN: ipv4:...: Connection refused").
std::string WhyUnhealthy(const grpc::Status& status) {
  const std::string& message = status.error_message();
  for (const char* cause : {"Connection refused", "No route to host", "Name or service not known",
                            "DNS resolution failed", "Connection reset"}) {
    if (absl::StrContains(message, cause)) return absl::AsciiStrToLower(cause);
  }
  if (status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED) {
    return "no answer to a health check within the check's timeout (stalled or overloaded?)";
  }
  return absl::StrCat("health check failed (", status.error_code(), "): ", message);
}

// Empty when `channel`'s server answers SERVING within `timeout`, else what it said instead.
std::string CheckHealth(const std::shared_ptr<grpc::Channel>& channel, absl::Duration timeout) {
  auto stub = grpc::health::v1::Health::NewStub(channel);
  // An upstream that was down has pushed the channel into exponential reconnect backoff (up to
  // minutes): start afresh, so readiness follows an upstream's return within one check. Not
  // wait-for-ready: a refused connection fails the check at once, saying so, where waiting
  // would only say the timeout passed.
  grpc::experimental::ChannelResetConnectionBackoff(channel.get());
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + absl::ToChronoMilliseconds(timeout));
  grpc::health::v1::HealthCheckRequest request;  // "": the server as a whole
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = stub->Check(&context, request, &response);
  if (!status.ok()) return WhyUnhealthy(status);
  if (response.status() != grpc::health::v1::HealthCheckResponse::SERVING) {
    return absl::StrCat(
        "reports ", grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status()));
  }
  return "";
}

}  // namespace

UpstreamHealth::UpstreamHealth(
    UpstreamHealthOptions options,
    std::function<std::shared_ptr<grpc::Channel>(const std::string&)> make_channel,
    std::function<void(bool, const std::string&)> on_check)
    : options_(std::move(options)), on_check_(std::move(on_check)) {
  if (!options_.grounder.empty()) {
    upstreams_.push_back({"grounder", options_.grounder, make_channel(options_.grounder)});
  }
  for (const std::string& address : options_.simulators) {
    upstreams_.push_back({"simulator", address, make_channel(address)});
  }
  problems_.assign(upstreams_.size(), "not checked yet");
  watcher_ = std::thread([this] { Run(); });
}

UpstreamHealth::~UpstreamHealth() {
  {
    absl::MutexLock lock(&mu_);
    stop_ = true;
  }
  watcher_.join();
}

bool UpstreamHealth::ReadyLocked() const {
  bool grounder = true, any_simulator = false, has_simulators = false;
  for (size_t i = 0; i < upstreams_.size(); ++i) {
    const bool serving = problems_[i].empty();
    if (upstreams_[i].role == "grounder") {
      grounder = grounder && serving;
    } else {
      has_simulators = true;
      any_simulator = any_simulator || serving;
    }
  }
  return grounder && (any_simulator || !has_simulators);
}

std::string UpstreamHealth::ProblemsLocked() const {
  std::string text;
  for (size_t i = 0; i < upstreams_.size(); ++i) {
    if (problems_[i].empty()) continue;
    absl::StrAppend(&text, text.empty() ? "" : "; ", upstreams_[i].role, " ", upstreams_[i].address,
                    ": ", problems_[i]);
  }
  return text;
}

bool UpstreamHealth::ready() const {
  absl::MutexLock lock(&mu_);
  return ready_;
}

absl::Status UpstreamHealth::AwaitReady(const Deadline& deadline,
                                        const CancellationFlag* cancel) const {
  absl::MutexLock lock(&mu_);
  // Upstreams that have served and are down now are not starting: say so at once. Waiting is
  // for a planner started before (or beside) its upstreams.
  const Deadline until =
      served_ ? Deadline::In(absl::ZeroDuration()) : deadline.Min(Deadline::In(options_.max_wait));
  while (!ready_) {
    if (cancel != nullptr && cancel->cancelled()) {
      return absl::CancelledError("cancelled while waiting for the planner's upstreams");
    }
    if (until.Expired()) {
      return absl::UnavailableError(
          absl::StrCat("the planner's upstreams are not serving: ", ProblemsLocked()));
    }
    // Short slices, so that a cancelled call stops waiting promptly.
    mu_.AwaitWithTimeout(absl::Condition(&ready_),
                         std::min(until.Remaining(), absl::Milliseconds(50)));
  }
  return absl::OkStatus();
}

void UpstreamHealth::Run() {
  for (;;) {
    std::vector<std::string> problems;
    for (const Upstream& upstream : upstreams_) {
      problems.push_back(CheckHealth(upstream.channel, options_.check_timeout));
    }
    bool ready = false;
    std::string text;
    {
      absl::MutexLock lock(&mu_);
      problems_ = std::move(problems);
      ready = ready_ = ReadyLocked();
      served_ = served_ || ready;
      text = ProblemsLocked();
    }
    if (on_check_) on_check_(ready, text);
    absl::MutexLock lock(&mu_);
    const absl::Duration pause = ready ? options_.interval : options_.interval / 4;
    if (mu_.AwaitWithTimeout(absl::Condition(&stop_), pause)) return;
  }
}

}  // namespace symbolizer::server
