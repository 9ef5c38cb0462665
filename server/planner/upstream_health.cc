#include "server/planner/upstream_health.h"

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "grpc_health/v1/health.grpc.pb.h"

namespace symbolizer::server {
namespace {

// Empty when `channel`'s server answers SERVING within `timeout`, else what it said instead.
std::string CheckHealth(const std::shared_ptr<grpc::Channel>& channel, absl::Duration timeout) {
  auto stub = grpc::health::v1::Health::NewStub(channel);
  // An upstream that was down has pushed the channel into exponential reconnect backoff (up to
  // minutes): start afresh, and give the connection the whole timeout to come up, so readiness
  // follows an upstream's return within one check.
  grpc::experimental::ChannelResetConnectionBackoff(channel.get());
  grpc::ClientContext context;
  context.set_wait_for_ready(true);
  context.set_deadline(std::chrono::system_clock::now() + absl::ToChronoMilliseconds(timeout));
  grpc::health::v1::HealthCheckRequest request;  // "": the server as a whole
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = stub->Check(&context, request, &response);
  if (!status.ok()) {
    return absl::StrCat("health check failed (", status.error_code(),
                        "): ", status.error_message());
  }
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
  const Deadline until = deadline.Min(Deadline::In(options_.max_wait));
  absl::MutexLock lock(&mu_);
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
      text = ProblemsLocked();
    }
    if (on_check_) on_check_(ready, text);
    absl::MutexLock lock(&mu_);
    const absl::Duration pause = ready ? options_.interval : options_.interval / 4;
    if (mu_.AwaitWithTimeout(absl::Condition(&stop_), pause)) return;
  }
}

}  // namespace symbolizer::server
