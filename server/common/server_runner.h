// Shared scaffolding of the three service binaries (and of the embedded CLI, which runs the same
// servers in-process): listen (plaintext, TLS or mTLS, optionally behind a bearer token),
// register services, the standard grpc.health.v1 service with a status per service, server
// reflection, message size limits, the RPC observer (request ids, metrics, JSON logs), the
// Prometheus /metrics endpoint, and graceful shutdown on SIGTERM/SIGINT.
#ifndef SYMBOLIZER_SERVER_COMMON_SERVER_RUNNER_H_
#define SYMBOLIZER_SERVER_COMMON_SERVER_RUNNER_H_

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "grpcpp/grpcpp.h"
#include "server/common/credentials.h"
#include "server/common/rpc_observer.h"

namespace prometheus {
class Exposer;
}

namespace symbolizer::server {

struct ServerOptions {
  // HOST:PORT to listen on; port 0 picks a free port (see ServerRunner::port()).
  std::string listen = "127.0.0.1:0";
  // Whether another process may listen on the same port (SO_REUSEPORT: the kernel then splits
  // the connections between them). Off: a taken port is an error at Start.
  bool share_port = false;
  // Limit on received and sent messages.
  int max_message_bytes = 256 << 20;
  // How long in-flight calls get to finish on shutdown before they are cancelled.
  absl::Duration shutdown_grace = absl::Seconds(5);
  // Connections are told to go away (GOAWAY) after this age; calls in flight finish, new calls
  // go over a new connection after the client re-resolves its target, so a fleet that grows
  // behind one DNS name gets traffic on its new members. Infinite: never.
  absl::Duration max_connection_age = absl::InfiniteDuration();
  // The server pings an idle connection after this long, to find dead peers (and keep
  // middleboxes from dropping it). Infinite: never.
  absl::Duration keepalive_time = absl::InfiniteDuration();
  // Plaintext unless TLS files are given.
  ServerSecurity security;
  // HOST:PORT for the Prometheus endpoint (GET /metrics); empty: none.
  std::string metrics_listen;
  // One JSON line per RPC; empty: no RPC log (metrics and request ids stay on). Called until the
  // server has shut down: a call may close, and be logged, during the shutdown.
  RpcLogSink rpc_log;
  // Health after Start(): SERVING, or NOT_SERVING until SetServing(true) (for a server that must
  // first find its own upstreams).
  bool serving_at_start = true;
  // The RPC observer (request ids, RPC metrics, rpc_log). Off only to measure what it costs
  // (bench_observer).
  bool observe_rpcs = true;
  // Where the RPCs are counted and what /metrics serves: the process's one Metrics, shared with
  // its services. Null: the runner makes its own.
  std::shared_ptr<Metrics> metrics;
};

class ServerRunner {
 public:
  explicit ServerRunner(ServerOptions options);
  ~ServerRunner();
  ServerRunner(const ServerRunner&) = delete;
  ServerRunner& operator=(const ServerRunner&) = delete;

  // Borrows `service`; `health_name` (e.g. "symbolizer.v1.SimulatorService") is the name its
  // health status is reported under. Call before Start().
  void AddService(grpc::Service* service, std::string health_name);

  // Builds and starts the server; every added service and "" report SERVING (or NOT_SERVING, see
  // ServerOptions::serving_at_start). INVALID_ARGUMENT for
  // bad security options or files, UNAVAILABLE when an address cannot be bound.
  absl::Status Start();
  // The bound port, after Start().
  int port() const { return port_; }
  // The bound metrics port, after Start() with metrics_listen (else 0).
  int metrics_port() const { return metrics_port_; }
  // The metrics this server counts its calls in (ServerOptions::metrics, or its own).
  Metrics& metrics() const { return *options_.metrics; }
  // "127.0.0.1:<port>" for a wildcard or loopback listen address, else host:port as given.
  std::string address() const;

  // Marks every service (and "") NOT_SERVING or SERVING again; after Shutdown() they stay
  // NOT_SERVING. Thread-safe.
  void SetServing(bool serving);
  // Stops accepting calls, lets in-flight calls finish until the grace period ends, then
  // cancels them. Idempotent.
  void Shutdown();
  // Blocks until the server has shut down.
  void Wait();

  // For mains: call first thing, before any thread exists, so SIGTERM and SIGINT stay pending
  // for WaitForShutdownSignal() instead of killing the process.
  static void BlockShutdownSignals();
  // Waits for SIGTERM or SIGINT (blocked with BlockShutdownSignals), then Shutdown(). Returns the
  // signal number.
  int WaitForShutdownSignalAndShutdown();

 private:
  ServerOptions options_;
  std::vector<std::pair<grpc::Service*, std::string>> services_;
  std::unique_ptr<prometheus::Exposer> exposer_;
  int metrics_port_ = 0;
  std::unique_ptr<grpc::Server> server_;
  // Calls in flight, which a shutdown cancels when its grace is nearly over (shutdown.h).
  std::shared_ptr<LiveCalls> live_calls_ = std::make_shared<LiveCalls>();
  int port_ = 0;
  // SetServing may run on another thread, even before Start() has finished.
  std::atomic<grpc::HealthCheckServiceInterface*> health_{nullptr};
  std::atomic<bool> shut_down_{false};
};

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_COMMON_SERVER_RUNNER_H_
