#include "server/common/shutdown.h"

#include <algorithm>
#include <chrono>
#include <thread>

#include "absl/synchronization/notification.h"

namespace symbolizer::server {

absl::Duration CancelCallsAfter(absl::Duration grace) {
  return grace - std::min(grace / 5, absl::Milliseconds(500));
}

void ShutdownWithinGrace(grpc::Server& server, LiveCalls* live, absl::Duration grace) {
  const auto deadline = std::chrono::system_clock::now() + absl::ToChronoNanoseconds(grace);
  absl::Notification done;
  std::thread canceller([&] {
    const absl::Duration drain = CancelCallsAfter(grace);
    if (live == nullptr || done.WaitForNotificationWithTimeout(drain)) return;
    live->Drain();
    if (!done.WaitForNotificationWithTimeout((grace - drain) / 2)) live->CancelAll();
  });
  server.Shutdown(deadline);
  done.Notify();
  canceller.join();
}

}  // namespace symbolizer::server
