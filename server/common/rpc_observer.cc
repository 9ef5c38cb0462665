#include "server/common/rpc_observer.h"

#include <cstdio>
#include <utility>

#include "absl/random/random.h"
#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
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

class RpcObserver final : public grpc::experimental::Interceptor {
 public:
  RpcObserver(grpc::experimental::ServerRpcInfo* info, const RpcLogSink* log)
      : info_(info), full_method_(info->method()), log_(log), start_(absl::Now()) {}

  // A call that ends without sending a status of its own was cancelled (client gone, deadline).
  ~RpcObserver() override {
    if (!finished_) Finish(grpc::StatusCode::CANCELLED, "");
  }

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
      peer_ = info_->server_context()->peer();
    }
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_INITIAL_METADATA)) {
      methods->GetSendInitialMetadata()->emplace(kRequestIdKey, request_id_);
    }
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS)) {
      // Recorded before the status leaves, so a client that has its reply sees it counted.
      const grpc::Status status = methods->GetSendStatus();
      Finish(status.error_code(), status.error_message());
    }
    methods->Proceed();
  }

 private:
  void Finish(grpc::StatusCode status_code, const std::string& message) {
    finished_ = true;
    const double seconds = absl::ToDoubleSeconds(absl::Now() - start_);
    const std::string code = absl::StatusCodeToString(static_cast<absl::StatusCode>(status_code));
    const auto [service, method] = SplitMethod(full_method_);
    Metrics::Get().RecordRpc(service, method, code, seconds);
    if (log_ == nullptr || !*log_) return;
    // Probes poll the health service every few seconds; only their failures are news.
    if (service == "grpc.health.v1.Health" && status_code == grpc::StatusCode::OK) return;
    nlohmann::json line = {
        {"time", absl::FormatTime("%Y-%m-%dT%H:%M:%E6SZ", start_, absl::UTCTimeZone())},
        {"service", std::string(service)},
        {"method", std::string(method)},
        {"request_id", request_id_},
        {"peer", peer_},
        {"code", code},
        {"latency_ms", seconds * 1e3},
    };
    if (!message.empty()) line["message"] = message.substr(0, 256);
    (*log_)(line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  }

  grpc::experimental::ServerRpcInfo* info_;
  const std::string full_method_;  // "/package.Service/Method"
  const RpcLogSink* log_;
  const absl::Time start_;
  std::string id_key_;
  std::string request_id_;
  std::string peer_;
  bool finished_ = false;
};

class RpcObserverFactory final : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  explicit RpcObserverFactory(RpcLogSink log) : log_(std::move(log)) {}
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override {
    return new RpcObserver(info, &log_);
  }

 private:
  const RpcLogSink log_;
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
    RpcLogSink log) {
  return std::make_unique<RpcObserverFactory>(std::move(log));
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
