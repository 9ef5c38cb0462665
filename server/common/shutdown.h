// Graceful shutdown that ends within its grace period: in-flight calls may
// finish until shortly before the grace ends; then the ones still running are
// drained (their stop tokens, StopTokenFromContext, fire, which ends even a
// compilation mid-way, and their handlers answer CANCELLED: what the client
// sees, not the UNAVAILABLE of a dropped connection), and what still runs
// half-way to the end of the grace is cancelled from the server side.
#ifndef SYMBOLIZER_SERVER_COMMON_SHUTDOWN_H_
#define SYMBOLIZER_SERVER_COMMON_SHUTDOWN_H_

#include "absl/time/time.h"
#include "grpcpp/server.h"
#include "server/common/rpc_observer.h"

namespace symbolizer::server {

// When, within `grace`, the calls still running are drained: a fifth of the
// grace (at most 500 ms) before its end, which leaves their handlers time to
// see it and answer.
absl::Duration CancelCallsAfter(absl::Duration grace);

// server.Shutdown with a deadline `grace` from now, draining `live` calls (may
// be null) after CancelCallsAfter(grace) and cancelling those left half-way to
// the end. Returns when the server has stopped accepting calls and the grace
// has passed or every call has ended.
void ShutdownWithinGrace(grpc::Server& server, LiveCalls* live, absl::Duration grace);

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_COMMON_SHUTDOWN_H_
