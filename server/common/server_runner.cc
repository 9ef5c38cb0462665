#include "server/common/server_runner.h"

#include <netdb.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/synchronization/mutex.h"
#include "client/channel.h"
#include "grpc_health/v1/health.pb.h"
#include "grpcpp/ext/proto_server_reflection_plugin.h"
#include "grpcpp/health_check_service_interface.h"
#include "prometheus/exposer.h"
#include "server/common/metrics.h"
#include "server/common/shutdown.h"

namespace symbolizer::server {
namespace {

bool IsLoopback(absl::string_view listen) {
  const std::string host = client::SplitHostPort(listen).first;
  return host == "localhost" || host == "::1" || absl::StartsWith(host, "127.");
}

// Why binding `listen` fails, as the system says it (e.g. "address already in use"); empty
// when a bind of our own succeeds or cannot be tried.
std::string WhyCannotBind(absl::string_view listen) {
  auto [host, port] = client::SplitHostPort(listen);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  addrinfo* found = nullptr;
  if (getaddrinfo(host.empty() ? nullptr : host.c_str(), port.c_str(), &hints, &found) != 0) {
    return "the host does not resolve";
  }
  std::string why;
  const int fd = socket(found->ai_family, found->ai_socktype, found->ai_protocol);
  if (fd >= 0) {
    if (bind(fd, found->ai_addr, found->ai_addrlen) != 0) why = std::strerror(errno);
    close(fd);
  }
  freeaddrinfo(found);
  return absl::AsciiStrToLower(why);
}

}  // namespace

ServerRunner::ServerRunner(ServerOptions options) : options_(std::move(options)) {
  if (options_.metrics == nullptr) options_.metrics = std::make_shared<Metrics>();
}

ServerRunner::~ServerRunner() {
  Shutdown();
  Wait();
}

void ServerRunner::AddService(grpc::Service* service, std::string health_name) {
  services_.emplace_back(service, std::move(health_name));
}

absl::Status ServerRunner::Start() {
  if (server_ != nullptr) return absl::FailedPreconditionError("server already started");
  // Debian's Abseil is built without NDEBUG, so absl::Mutex keeps a lock graph for deadlock
  // detection on every lock even in our release builds (3 % of a loaded planner's CPU).
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> credentials =
      MakeServerCredentials(options_.security, *options_.metrics);
  if (!credentials.ok()) return credentials.status();
  if (!options_.metrics_listen.empty() && exposer_ == nullptr) {
    // prometheus-cpp (civetweb) reports a port it cannot bind by throwing.
    try {
      exposer_ = std::make_unique<prometheus::Exposer>(options_.metrics_listen);
    } catch (const std::exception& e) {
      return absl::UnavailableError(
          absl::StrCat("cannot serve metrics on ", options_.metrics_listen, ": ", e.what()));
    }
    exposer_->RegisterCollectable(options_.metrics->registry());
    const std::vector<int> ports = exposer_->GetListeningPorts();
    metrics_port_ = ports.empty() ? 0 : ports.front();
  }
  // The health service's messages in the generated descriptor pool, so that reflection can
  // describe grpc.health.v1.Health too (the built-in service does not link them).
  grpc::health::v1::HealthCheckRequest::descriptor();
  // Both are process-wide switches that take effect for servers built afterwards.
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options_.listen, *credentials, &port_);
  // gRPC sets SO_REUSEPORT by default: a second server on a taken port would start, and the
  // kernel would split the old one's traffic with it.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, options_.share_port ? 1 : 0);
  builder.SetMaxReceiveMessageSize(options_.max_message_bytes);
  builder.SetMaxSendMessageSize(options_.max_message_bytes);
  auto milliseconds = [](absl::Duration d) {
    return static_cast<int>(std::min<int64_t>(absl::ToInt64Milliseconds(d), INT32_MAX));
  };
  if (options_.max_connection_age != absl::InfiniteDuration()) {
    builder.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_MS,
                               milliseconds(options_.max_connection_age));
    builder.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_GRACE_MS, INT32_MAX);
  }
  if (options_.keepalive_time != absl::InfiniteDuration()) {
    builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, milliseconds(options_.keepalive_time));
    builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 20000);
  }
  // Our clients ping every kClientKeepaliveTime while they have calls open, to find a stalled
  // server within seconds (client/channel.cc): accept that.
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS,
                             milliseconds(client::kClientKeepaliveTime / 2));
  for (auto& [service, name] : services_) builder.RegisterService(service);
  if (options_.observe_rpcs) {
    std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> observers;
    std::vector<std::string> served;
    for (const auto& [service, name] : services_) served.push_back(name);
    observers.push_back(
        MakeRpcObserverFactory(options_.rpc_log, live_calls_, *options_.metrics, served));
    builder.experimental().SetInterceptorCreators(std::move(observers));
  }
  server_ = builder.BuildAndStart();
  if (server_ == nullptr || port_ == 0) {
    server_.reset();
    const std::string why = WhyCannotBind(options_.listen);
    return absl::UnavailableError(
        absl::StrCat("cannot listen on ", options_.listen, why.empty() ? "" : ": ", why));
  }
  if (!IsLoopback(options_.listen) && options_.security.tls_cert_file.empty()) {
    std::fprintf(stderr,
                 "warning: serving %s in plaintext without a token: anyone who can reach it can "
                 "use it (give --tls_cert/--tls_key and --auth_token_file, or listen on "
                 "127.0.0.1)\n",
                 options_.listen.c_str());
  }
  health_ = server_->GetHealthCheckService();
  SetServing(options_.serving_at_start);
  return absl::OkStatus();
}

std::string ServerRunner::address() const {
  absl::string_view host = options_.listen;
  if (size_t colon = host.rfind(':'); colon != absl::string_view::npos)
    host = host.substr(0, colon);
  if (host.empty() || host == "0.0.0.0" || host == "[::]" || host == "::" || host == "localhost") {
    host = "127.0.0.1";
  }
  return absl::StrCat(host, ":", port_);
}

void ServerRunner::SetServing(bool serving) {
  grpc::HealthCheckServiceInterface* health = health_.load();
  if (health == nullptr || (serving && shut_down_)) return;
  health->SetServingStatus(serving);  // every registered name
  health->SetServingStatus("", serving);
  for (auto& [service, name] : services_) health->SetServingStatus(name, serving);
}

void ServerRunner::Shutdown() {
  if (server_ == nullptr || shut_down_.exchange(true)) return;
  SetServing(false);
  // And no later SetServing(true) from another thread can undo it.
  if (grpc::HealthCheckServiceInterface* health = health_.load()) health->Shutdown();
  ShutdownWithinGrace(*server_, live_calls_.get(), options_.shutdown_grace);
}

void ServerRunner::Wait() {
  if (server_ != nullptr) server_->Wait();
}

void ServerRunner::BlockShutdownSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

int ServerRunner::WaitForShutdownSignalAndShutdown() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  int signal_number = 0;
  while (sigwait(&set, &signal_number) != 0) {
  }
  Shutdown();
  Wait();
  return signal_number;
}

}  // namespace symbolizer::server
