// The few lines every service main shares: flags for listening and message size, and running a
// ServerRunner until SIGTERM/SIGINT.
#ifndef SYMBOLIZER_SERVER_COMMON_MAIN_UTIL_H_
#define SYMBOLIZER_SERVER_COMMON_MAIN_UTIL_H_

#include <functional>
#include <string>

#include "server/common/server_runner.h"

namespace symbolizer::server {

// ServerOptions from --listen (default `default_listen`), --max_message_bytes (default
// `default_max_message_bytes`: what the service's requests need), --shutdown_grace_seconds,
// --max_connection_age_seconds, --keepalive_seconds, --tls_cert/--tls_key/--tls_client_ca,
// --auth_token_file, --metrics_listen and --log_rpcs.
ServerOptions ServerOptionsFromFlags(const std::string& default_listen,
                                     int default_max_message_bytes = 256 << 20);

// The planner's and the grounder's messages: a task spec (kMaxSpecBytes) and an observation
// (kMaxObservationBytes) with room to spare, so that a larger request is refused by gRPC as it
// arrives, before it is held.
inline constexpr int kRequestMessageBytes = 64 << 20;

// Starts `runner`, runs `on_started` (if any), prints "<name> listening on HOST:PORT" to stderr,
// waits for SIGTERM/SIGINT, shuts down gracefully. Returns the process exit code (0 after a
// signal, 2 if it cannot start).
int ServeUntilSignal(ServerRunner& runner, const std::string& name,
                     const std::function<void()>& on_started = {});

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_COMMON_MAIN_UTIL_H_
