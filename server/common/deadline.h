// The bridge from a call's gRPC deadline (system clock) to core's Deadline (steady clock), so
// child calls and searches see the time the client left them; from the call's deadline and
// request id to core's CallContext, which child calls carry; and from the call's cancellation
// to core's StopToken.
#ifndef SYMBOLIZER_SERVER_COMMON_DEADLINE_H_
#define SYMBOLIZER_SERVER_COMMON_DEADLINE_H_

#include <chrono>

#include "core/util/call_context.h"
#include "core/util/deadline.h"
#include "grpcpp/server_context.h"
#include "server/common/rpc_observer.h"

namespace symbolizer::server {

inline Deadline DeadlineFromContext(const grpc::ServerContextBase& context) {
  const auto at = context.deadline();
  if (at == std::chrono::system_clock::time_point::max()) return Deadline::Infinite();
  const auto left = at - std::chrono::system_clock::now();
  return Deadline::At(Deadline::Clock::now() +
                      std::chrono::duration_cast<Deadline::Clock::duration>(left));
}

// The call's deadline and request id, for the child calls made while serving it.
inline CallContext CallContextOf(const grpc::ServerContextBase& context) {
  return CallContext(DeadlineFromContext(context), RequestIdOf(context));
}

// The call's stop token: its deadline, and cancellation once the client cancels, the deadline
// passes, or a shutdown drains the calls its grace period did not let finish (shutdown.h).
inline StopToken StopTokenFromContext(const grpc::ServerContextBase& context) {
  return StopToken{DeadlineFromContext(context),
                   [&context] { return context.IsCancelled() || LiveCalls::Draining(context); }};
}

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_COMMON_DEADLINE_H_
