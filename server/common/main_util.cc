#include "server/common/main_util.h"

#include <cstdio>

#include "absl/flags/flag.h"
#include "absl/time/time.h"

ABSL_FLAG(std::string, listen, "", "HOST:PORT to listen on (port 0: any free port)");
ABSL_FLAG(int, max_message_bytes, 256 << 20, "largest message received or sent, in bytes");
ABSL_FLAG(double, shutdown_grace_seconds, 5,
          "on SIGTERM/SIGINT, how long in-flight calls may finish before they are cancelled");

namespace symbolizer::server {

ServerOptions ServerOptionsFromFlags(const std::string& default_listen) {
  ServerOptions options;
  const std::string listen = absl::GetFlag(FLAGS_listen);
  options.listen = listen.empty() ? default_listen : listen;
  options.max_message_bytes = absl::GetFlag(FLAGS_max_message_bytes);
  options.shutdown_grace = absl::Seconds(absl::GetFlag(FLAGS_shutdown_grace_seconds));
  return options;
}

int ServeUntilSignal(ServerRunner& runner, const std::string& name) {
  if (absl::Status started = runner.Start(); !started.ok()) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), std::string(started.message()).c_str());
    return 2;
  }
  std::fprintf(stderr, "%s listening on %s\n", name.c_str(), runner.address().c_str());
  std::fflush(stderr);
  const int signal_number = runner.WaitForShutdownSignalAndShutdown();
  std::fprintf(stderr, "%s: signal %d, shut down\n", name.c_str(), signal_number);
  return 0;
}

}  // namespace symbolizer::server
