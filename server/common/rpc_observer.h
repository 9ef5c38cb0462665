// The one place every RPC of every service is observed, as a gRPC server interceptor: it gives
// the call a request id (the client's `x-request-id` metadata when it is a sane token, else a
// fresh one), echoes it in the response metadata, records the RPC in Metrics (count by code,
// latency), and writes one JSON line per RPC to the log sink. Both record the status the client
// receives: CANCELLED for a call cancelled before its handler answered, and INVALID_ARGUMENT with
// a message for a request gRPC could not parse (which gRPC itself answers with an empty message).
#ifndef SYMBOLIZER_SERVER_COMMON_RPC_OBSERVER_H_
#define SYMBOLIZER_SERVER_COMMON_RPC_OBSERVER_H_

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"
#include "grpcpp/server_context.h"
#include "grpcpp/support/server_interceptor.h"
#include "server/common/metrics.h"

namespace symbolizer::server {

inline constexpr char kRequestIdKey[] = "x-request-id";

// Receives one JSON object per RPC, without the newline.
using RpcLogSink = std::function<void(absl::string_view line)>;
// Writes each line to stderr (one write per line, so lines of concurrent calls do not mix).
RpcLogSink StderrRpcLog();

// The calls in flight on one server, so that a shutdown can end those its grace period did not
// let finish: first asking them to stop (their stop tokens fire and their handlers answer
// CANCELLED themselves, which the client receives), then cancelling what is still running.
// Thread-safe.
class LiveCalls {
 public:
  void Add(grpc::ServerContextBase* call);
  void Remove(grpc::ServerContextBase* call);
  // Marks every call in flight as ended by the shutdown (Draining). Returns how many.
  size_t Drain();
  // TryCancel() on every call still in flight (for handlers that poll nothing). Returns how many.
  size_t CancelAll();
  // True once a Drain() marked `call` (StopTokenFromContext polls it).
  static bool Draining(const grpc::ServerContextBase& call);

 private:
  absl::Mutex mu_;
  absl::flat_hash_set<grpc::ServerContextBase*> calls_ ABSL_GUARDED_BY(mu_);
};

// `log` may be empty: metrics and request ids only. `live` (optional) tracks the calls in flight.
// The calls are counted in `metrics`, which must outlive the server. `served` names the services
// this server serves: a call to another one is answered UNIMPLEMENTED saying which it serves
// ("this server serves symbolizer.v1.PlannerService, ...; not symbolizer.v1.SimulatorService"),
// so a client that dialled the wrong address is told so.
std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> MakeRpcObserverFactory(
    RpcLogSink log, std::shared_ptr<LiveCalls> live, Metrics& metrics,
    std::vector<std::string> served = {});

// The metric labels of a method: itself when this binary knows it (its descriptor is linked in, or
// it is the health service), else {"unknown", "unknown"}, so that callers cannot grow /metrics
// without bound by inventing method names.
std::pair<std::string, std::string> MethodLabels(absl::string_view full_method);

// The call's request id as the observer set it ("" on a server without the observer).
std::string RequestIdOf(const grpc::ServerContextBase& context);

// True for the ids the observer keeps from clients: 1 to 64 of [A-Za-z0-9._:-].
bool IsValidRequestId(absl::string_view id);

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_COMMON_RPC_OBSERVER_H_
