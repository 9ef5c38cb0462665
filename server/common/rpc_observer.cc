#include "server/common/rpc_observer.h"

#include <chrono>
#include <cstdio>
#include <optional>
#include <utility>

#include "absl/random/random.h"
#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "google/protobuf/descriptor.h"
#include "nlohmann/json.hpp"
#include "server/common/metrics.h"

namespace symbolizer::server {
namespace {

using grpc::experimental::InterceptionHookPoints;

std::string NewRequestId() {
  thread_local absl::BitGen gen;
  return absl::StrFormat("%016x", absl::Uniform<uint64_t>(gen));
}

// "/symbolizer.v1.SimulatorService/Expand" -> ("symbolizer.v1.SimulatorService", "Expand").
std::pair<absl::string_view, absl::string_view> SplitMethod(absl::string_view full) {
  if (absl::StartsWith(full, "/")) full.remove_prefix(1);
  const size_t slash = full.rfind('/');
  if (slash == absl::string_view::npos) return {"", full};
  return {full.substr(0, slash), full.substr(slash + 1)};
}

// The grpc_method label: "package.Service/Method" for a method this binary knows, else "other"
// (gRPC's convention), so callers cannot grow /metrics by inventing names.
std::string MetricMethod(absl::string_view full_method) {
  const auto [service, method] = MethodLabels(full_method);
  return service == "unknown" ? std::string("other") : absl::StrCat(service, "/", method);
}

// gRPC answers a request it cannot parse with an empty message: INTERNAL from synchronous
// handlers, UNIMPLEMENTED from callback ones. Our handlers always say why they fail.
bool IsUnparsedRequest(const grpc::Status& status) {
  return status.error_message().empty() && (status.error_code() == grpc::StatusCode::INTERNAL ||
                                            status.error_code() == grpc::StatusCode::UNIMPLEMENTED);
}

class RpcObserver final : public grpc::experimental::Interceptor {
 public:
  RpcObserver(grpc::experimental::ServerRpcInfo* info, const RpcLogSink* log, LiveCalls* live,
              Metrics& metrics, const std::vector<std::string>* served)
      : context_(info->server_context()),
        full_method_(info->method()),
        log_(log),
        live_(live),
        metrics_(metrics),
        metric_method_(MetricMethod(full_method_)),
        served_(served),
        start_(absl::Now()) {
    if (live_ != nullptr) live_->Add(context_);
    metrics_.RpcStarted(metric_method_);
  }

  // A call that ends without sending a status of its own was cancelled (client gone, deadline).
  // Runs while gRPC destroys the call's context: the context must not be asked anything here.
  ~RpcObserver() override { Closed(/*context_alive=*/false); }

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::POST_RECV_INITIAL_METADATA)) {
      std::multimap<grpc::string_ref, grpc::string_ref>* metadata =
          methods->GetRecvInitialMetadata();
      auto [begin, end] = metadata->equal_range(kRequestIdKey);
      for (auto it = begin; it != end; ++it) {
        const absl::string_view id(it->second.data(), it->second.size());
        if (IsValidRequestId(id)) request_id_ = std::string(id);
      }
      if (request_id_.empty()) request_id_ = NewRequestId();
      // Appended last, so RequestIdOf (which takes the last value) sees the id in force.
      // The strings live in this interceptor, which lives as long as the call.
      id_key_ = kRequestIdKey;
      metadata->emplace(grpc::string_ref(id_key_), grpc::string_ref(request_id_));
      peer_ = context_->peer();
      deadline_ = context_->deadline();
    }
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_INITIAL_METADATA)) {
      methods->GetSendInitialMetadata()->emplace(kRequestIdKey, request_id_);
    }
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS)) {
      // Recorded before the status leaves, so a client that has its reply sees it counted.
      grpc::Status status = methods->GetSendStatus();
      if (const std::string elsewhere = NotServedHere(status); !elsewhere.empty()) {
        status = grpc::Status(grpc::StatusCode::UNIMPLEMENTED, elsewhere);
        methods->ModifySendStatus(status);
      } else if (IsUnparsedRequest(status) && metric_method_ != "other") {
        status = grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                              absl::StrCat("the request is not a valid ", full_method_,
                                           " message (malformed protobuf, or a string field that "
                                           "is not UTF-8)"));
        methods->ModifySendStatus(status);
        // gRPC gives the same status when the client went away before its request arrived:
        // which of the two it was is known only once the call has closed.
        unparsed_ = status;
        methods->Proceed();
        return;
      }
      if (context_->IsCancelled()) {
        // Cancelled first (by the client, its deadline or a shutdown): the client got
        // DEADLINE_EXCEEDED or CANCELLED, never the handler's status.
        status = grpc::Status(
            CancelledCode(), absl::StrCat("cancelled before the handler answered ",
                                          absl::StatusCodeToString(
                                              static_cast<absl::StatusCode>(status.error_code()))));
      }
      Finish(status.error_code(), status.error_message());
    }
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::POST_RECV_CLOSE)) {
      Closed(/*context_alive=*/true);
    }
    methods->Proceed();
  }

 private:
  // For an UNIMPLEMENTED that gRPC gives a method of a service this server does not serve: what
  // it serves instead. Empty otherwise.
  std::string NotServedHere(const grpc::Status& status) const {
    if (served_ == nullptr || served_->empty() || !status.error_message().empty() ||
        status.error_code() != grpc::StatusCode::UNIMPLEMENTED) {
      return "";
    }
    const std::string service(SplitMethod(full_method_).first);
    for (const std::string& s : *served_) {
      if (s == service) return "";
    }
    return absl::StrCat("this server serves ", absl::StrJoin(*served_, ", "), "; not ",
                        service.empty() ? full_method_ : service,
                        " (is the address that of another service?)");
  }

  // The call has closed: record it, if its status is not recorded yet. A request gRPC could not
  // parse was malformed if its client was still there; where the context can no longer be
  // asked, a deadline that has passed says the client gave up.
  void Closed(bool context_alive) {
    if (finished_) return;
    const bool gave_up = context_alive ? context_->IsCancelled() : PastDeadline();
    if (unparsed_ && !gave_up) {
      Finish(unparsed_->error_code(), unparsed_->error_message());
    } else {
      Finish(CancelledCode(), "");
    }
  }

  // Whether the call's deadline has passed, give or take a transfer: a client whose deadline
  // passes cancels the call, and that reaches us before our copy of its deadline, which it set
  // on arrival, one transfer later.
  bool PastDeadline() const {
    constexpr auto kTransferSlack = std::chrono::milliseconds(250);
    return deadline_ <= std::chrono::system_clock::now() + kTransferSlack;
  }
  // What the client of a cancelled call saw.
  grpc::StatusCode CancelledCode() const {
    return PastDeadline() ? grpc::StatusCode::DEADLINE_EXCEEDED : grpc::StatusCode::CANCELLED;
  }

  void Finish(grpc::StatusCode status_code, const std::string& message) {
    finished_ = true;
    if (live_ != nullptr) live_->Remove(context_);
    const double seconds = absl::ToDoubleSeconds(absl::Now() - start_);
    const std::string code = absl::StatusCodeToString(static_cast<absl::StatusCode>(status_code));
    metrics_.RpcFinished(metric_method_, code, seconds);
    const auto [service, method] = SplitMethod(full_method_);
    if (log_ == nullptr || !*log_) return;
    // Probes poll the health service every few seconds; only their failures are news.
    if (service == "grpc.health.v1.Health" && status_code == grpc::StatusCode::OK) return;
    nlohmann::json line = {
        {"time", absl::FormatTime("%Y-%m-%dT%H:%M:%E6SZ", start_, absl::UTCTimeZone())},
        {"service", std::string(service.substr(0, 128))},
        {"method", std::string(method.substr(0, 128))},
        {"request_id", request_id_},
        {"peer", peer_},
        {"code", code},
        {"latency_ms", seconds * 1e3},
    };
    if (!message.empty()) line["message"] = message.substr(0, 256);
    (*log_)(line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  }

  grpc::ServerContextBase* const context_;  // a key only, once the call is being destroyed
  std::chrono::system_clock::time_point deadline_ = std::chrono::system_clock::time_point::max();
  const std::string full_method_;  // "/package.Service/Method"
  const RpcLogSink* log_;
  LiveCalls* const live_;
  Metrics& metrics_;
  const std::string metric_method_;
  const std::vector<std::string>* const served_;
  const absl::Time start_;
  std::string id_key_;
  std::string request_id_;
  std::string peer_;
  bool finished_ = false;
  std::optional<grpc::Status> unparsed_;  // sent for a request gRPC could not parse
};

class RpcObserverFactory final : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  RpcObserverFactory(RpcLogSink log, std::shared_ptr<LiveCalls> live, Metrics& metrics,
                     std::vector<std::string> served)
      : log_(std::move(log)),
        live_(std::move(live)),
        metrics_(metrics),
        served_(std::move(served)) {}
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override {
    return new RpcObserver(info, &log_, live_.get(), metrics_, &served_);
  }

 private:
  const RpcLogSink log_;
  const std::shared_ptr<LiveCalls> live_;
  Metrics& metrics_;
  const std::vector<std::string> served_;
};

}  // namespace

RpcLogSink StderrRpcLog() {
  return [](absl::string_view line) {
    std::string out(line);
    out += '\n';
    std::fwrite(out.data(), 1, out.size(), stderr);
  };
}

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> MakeRpcObserverFactory(
    RpcLogSink log, std::shared_ptr<LiveCalls> live, Metrics& metrics,
    std::vector<std::string> served) {
  return std::make_unique<RpcObserverFactory>(std::move(log), std::move(live), metrics,
                                              std::move(served));
}

namespace {

// The calls some server's shutdown has drained, over every server of the process.
struct DrainedCalls {
  absl::Mutex mu;
  absl::flat_hash_set<const grpc::ServerContextBase*> calls ABSL_GUARDED_BY(mu);
};
DrainedCalls& Drained() {
  static DrainedCalls* drained = new DrainedCalls;
  return *drained;
}

}  // namespace

void LiveCalls::Add(grpc::ServerContextBase* call) {
  absl::MutexLock lock(&mu_);
  calls_.insert(call);
}

void LiveCalls::Remove(grpc::ServerContextBase* call) {
  {
    absl::MutexLock lock(&mu_);
    calls_.erase(call);
  }
  absl::MutexLock lock(&Drained().mu);
  Drained().calls.erase(call);
}

size_t LiveCalls::Drain() {
  absl::MutexLock lock(&mu_);
  absl::MutexLock drained_lock(&Drained().mu);
  Drained().calls.insert(calls_.begin(), calls_.end());
  return calls_.size();
}

size_t LiveCalls::CancelAll() {
  absl::MutexLock lock(&mu_);
  for (grpc::ServerContextBase* call : calls_) call->TryCancel();
  return calls_.size();
}

bool LiveCalls::Draining(const grpc::ServerContextBase& call) {
  absl::MutexLock lock(&Drained().mu);
  return Drained().calls.contains(&call);
}

std::pair<std::string, std::string> MethodLabels(absl::string_view full_method) {
  const auto [service, method] = SplitMethod(full_method);
  const bool health =
      service == "grpc.health.v1.Health" && (method == "Check" || method == "Watch");
  const google::protobuf::ServiceDescriptor* descriptor =
      health ? nullptr
             : google::protobuf::DescriptorPool::generated_pool()->FindServiceByName(
                   std::string(service));
  if (health || (descriptor != nullptr && descriptor->FindMethodByName(std::string(method)))) {
    return {std::string(service), std::string(method)};
  }
  return {"unknown", "unknown"};
}

std::string RequestIdOf(const grpc::ServerContextBase& context) {
  auto [begin, end] = context.client_metadata().equal_range(kRequestIdKey);
  std::string id;
  for (auto it = begin; it != end; ++it) id.assign(it->second.data(), it->second.size());
  return IsValidRequestId(id) ? id : "";
}

bool IsValidRequestId(absl::string_view id) {
  if (id.empty() || id.size() > 64) return false;
  for (char c : id) {
    if (!absl::ascii_isalnum(c) && c != '.' && c != '_' && c != ':' && c != '-') return false;
  }
  return true;
}

}  // namespace symbolizer::server
