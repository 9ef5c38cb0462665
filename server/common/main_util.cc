#include "server/common/main_util.h"

#include <cstdio>

#include "absl/flags/flag.h"
#include "absl/time/time.h"

ABSL_FLAG(std::string, listen, "",
          "HOST:PORT to listen on (port 0: any free port); default: the service's port on "
          "127.0.0.1 (give 0.0.0.0:PORT, with TLS and a token, to serve other machines)");
ABSL_FLAG(bool, share_port, false,
          "let another process listen on the same port (SO_REUSEPORT: the kernel splits the "
          "connections); off, a taken port is an error at startup");
ABSL_FLAG(int, max_message_bytes, 0,
          "largest message received or sent, in bytes; 0: the service's own (planner and "
          "grounder 64 MiB, simulator 256 MiB)");
ABSL_FLAG(double, shutdown_grace_seconds, 5,
          "on SIGTERM/SIGINT, how long in-flight calls may finish before they are cancelled");
ABSL_FLAG(double, max_connection_age_seconds, 300,
          "clients are asked to reconnect (and re-resolve DNS, finding new replicas) after a "
          "connection is this old; calls in flight finish first. 0: never");
ABSL_FLAG(double, keepalive_seconds, 60,
          "ping an idle client connection after this long to detect dead peers; 0: never");
ABSL_FLAG(std::string, tls_cert, "", "PEM certificate chain: serve TLS (with --tls_key)");
ABSL_FLAG(std::string, tls_key, "", "PEM private key of --tls_cert");
ABSL_FLAG(std::string, tls_client_ca, "",
          "PEM CA bundle: mutual TLS, clients must present a certificate it signed");
ABSL_FLAG(std::string, auth_token_file, "",
          "file holding a bearer token every call must send as 'authorization: Bearer TOKEN' "
          "(health checks excepted; needs TLS)");
ABSL_FLAG(std::string, metrics_listen, "",
          "HOST:PORT serving Prometheus metrics at /metrics (empty: off)");
ABSL_FLAG(bool, log_rpcs, true, "one JSON line per RPC on stderr (request id, code, latency)");

namespace symbolizer::server {

ServerOptions ServerOptionsFromFlags(const std::string& default_listen,
                                     int default_max_message_bytes) {
  ServerOptions options;
  const std::string listen = absl::GetFlag(FLAGS_listen);
  options.listen = listen.empty() ? default_listen : listen;
  options.share_port = absl::GetFlag(FLAGS_share_port);
  const int max_message_bytes = absl::GetFlag(FLAGS_max_message_bytes);
  options.max_message_bytes = max_message_bytes > 0 ? max_message_bytes : default_max_message_bytes;
  options.shutdown_grace = absl::Seconds(absl::GetFlag(FLAGS_shutdown_grace_seconds));
  auto seconds_or_never = [](double s) {
    return s > 0 ? absl::Seconds(s) : absl::InfiniteDuration();
  };
  options.max_connection_age = seconds_or_never(absl::GetFlag(FLAGS_max_connection_age_seconds));
  options.keepalive_time = seconds_or_never(absl::GetFlag(FLAGS_keepalive_seconds));
  options.security.tls_cert_file = absl::GetFlag(FLAGS_tls_cert);
  options.security.tls_key_file = absl::GetFlag(FLAGS_tls_key);
  options.security.tls_client_ca_file = absl::GetFlag(FLAGS_tls_client_ca);
  options.security.auth_token_file = absl::GetFlag(FLAGS_auth_token_file);
  options.metrics_listen = absl::GetFlag(FLAGS_metrics_listen);
  if (absl::GetFlag(FLAGS_log_rpcs)) options.rpc_log = StderrRpcLog();
  return options;
}

int ServeUntilSignal(ServerRunner& runner, const std::string& name,
                     const std::function<void()>& on_started) {
  if (absl::Status started = runner.Start(); !started.ok()) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), std::string(started.message()).c_str());
    return 2;
  }
  if (on_started) on_started();
  // The "listening on" line comes last: who waits for it finds everything up.
  if (runner.metrics_port() != 0) {
    std::fprintf(stderr, "%s metrics on port %d\n", name.c_str(), runner.metrics_port());
  }
  std::fprintf(stderr, "%s listening on %s\n", name.c_str(), runner.address().c_str());
  std::fflush(stderr);
  const int signal_number = runner.WaitForShutdownSignalAndShutdown();
  std::fprintf(stderr, "%s: signal %d, shut down\n", name.c_str(), signal_number);
  return 0;
}

}  // namespace symbolizer::server
