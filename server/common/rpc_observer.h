// The one place every RPC of every service is observed, as a gRPC server interceptor: it gives
// the call a request id (the client's `x-request-id` metadata when it is a sane token, else a
// fresh one), echoes it in the response metadata, records the RPC in Metrics (count by code,
// latency), and writes one JSON line per RPC to the log sink.
#ifndef SYMBOLIZER_SERVER_COMMON_RPC_OBSERVER_H_
#define SYMBOLIZER_SERVER_COMMON_RPC_OBSERVER_H_

#include <functional>
#include <memory>
#include <string>

#include "absl/strings/string_view.h"
#include "grpcpp/server_context.h"
#include "grpcpp/support/server_interceptor.h"

namespace symbolizer::server {

inline constexpr char kRequestIdKey[] = "x-request-id";

// Receives one JSON object per RPC, without the newline.
using RpcLogSink = std::function<void(absl::string_view line)>;
// Writes each line to stderr (one write per line, so lines of concurrent calls do not mix).
RpcLogSink StderrRpcLog();

// `log` may be empty: metrics and request ids only.
std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> MakeRpcObserverFactory(
    RpcLogSink log);

// The call's request id as the observer set it ("" on a server without the observer).
std::string RequestIdOf(const grpc::ServerContextBase& context);

// True for the ids the observer keeps from clients: 1 to 64 of [A-Za-z0-9._:-].
bool IsValidRequestId(absl::string_view id);

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_COMMON_RPC_OBSERVER_H_
