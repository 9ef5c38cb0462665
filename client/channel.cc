#include "client/channel.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>

#include <algorithm>
#include <chrono>
#include <utility>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"

namespace symbolizer::client {
namespace {

std::shared_ptr<grpc::ChannelCredentials> CredentialsOf(const ChannelSecurity& security) {
  if (!security.tls) return grpc::InsecureChannelCredentials();
  grpc::SslCredentialsOptions options;
  options.pem_root_certs = security.root_certs;
  options.pem_cert_chain = security.cert_chain;
  options.pem_private_key = security.private_key;
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::SslCredentials(options);
  if (security.bearer_token.empty()) return credentials;
  return grpc::CompositeChannelCredentials(credentials,
                                           grpc::AccessTokenCredentials(security.bearer_token));
}

}  // namespace

absl::StatusOr<ChannelSecurity> LoadChannelSecurity(const ChannelSecurityFiles& files) {
  ChannelSecurity security;
  security.tls = files.tls || !files.ca_file.empty() || !files.cert_file.empty() ||
                 !files.key_file.empty() || !files.server_name.empty();
  if (files.cert_file.empty() != files.key_file.empty()) {
    return absl::InvalidArgumentError(
        "a client certificate needs both its certificate and its key file");
  }
  if (!files.token_file.empty() && !security.tls) {
    return absl::InvalidArgumentError(
        "a bearer token needs TLS (give the server's CA): it must not be sent in plaintext");
  }
  absl::StatusOr<TlsMaterial> read = ReadTlsFiles(files);
  if (!read.ok()) return read.status();
  security.root_certs = std::move(read->ca);
  security.cert_chain = std::move(read->cert_chain);
  security.private_key = std::move(read->private_key);
  security.bearer_token = std::move(read->token);
  security.server_name = files.server_name;
  return security;
}

std::shared_ptr<grpc::Channel> MakeChannel(const std::string& target,
                                           const ChannelSecurity& security, int max_message_bytes) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(max_message_bytes);
  args.SetMaxSendMessageSize(max_message_bytes);
  // A name may stand for many replicas (a headless Service, `compose --scale`): spread calls
  // over every address it resolves to, whether spelled host:port or dns:///host:port. The set
  // follows DNS: it is resolved again whenever a connection closes, which servers force by
  // their maximum connection age.
  args.SetLoadBalancingPolicyName("round_robin");
  // Re-resolution is rate limited (gRPC's default: 30 s); 5 s lets a new replica get calls soon
  // after the first connection is recycled, at a bounded cost to DNS.
  args.SetInt(GRPC_ARG_DNS_MIN_TIME_BETWEEN_RESOLUTIONS_MS, 5000);
  // While calls are open, ping the server: a stalled one (alive, its TCP up, nothing answering)
  // fails them UNAVAILABLE within kClientKeepaliveTime + kClientKeepaliveTimeout, so a long call
  // such as a Reset's compile fails over in seconds instead of waiting for its deadline.
  args.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS,
              static_cast<int>(absl::ToInt64Milliseconds(kClientKeepaliveTime)));
  args.SetInt(GRPC_ARG_KEEPALIVE_TIMEOUT_MS,
              static_cast<int>(absl::ToInt64Milliseconds(kClientKeepaliveTimeout)));
  args.SetInt(GRPC_ARG_HTTP2_MAX_PINGS_WITHOUT_DATA, 0);  // a compile sends no data for long
  // A connection attempt to a server that accepts TCP but never answers (stalled) gives up
  // after as long, not gRPC's default of 20 s, so calls queued on it fail over.
  args.SetInt(
      GRPC_ARG_MIN_RECONNECT_BACKOFF_MS,
      static_cast<int>(absl::ToInt64Milliseconds(kClientKeepaliveTime + kClientKeepaliveTimeout)));
  if (security.tls && !security.server_name.empty()) {
    args.SetSslTargetNameOverride(security.server_name);
  }
  return grpc::CreateCustomChannel(target, CredentialsOf(security), args);
}

std::vector<std::string> ResolveNow(const std::string& target) {
  absl::string_view rest = target;
  if (absl::ConsumePrefix(&rest, "dns:")) {
    // dns:[//authority]/host:port
    if (absl::ConsumePrefix(&rest, "//")) {
      const size_t slash = rest.find('/');
      if (slash == absl::string_view::npos) return {};
      rest.remove_prefix(slash + 1);
    }
  } else if (absl::StrContains(rest, ":/") || absl::StartsWith(rest, "unix:") ||
             absl::StartsWith(rest, "ipv4:") || absl::StartsWith(rest, "ipv6:")) {
    return {};
  }
  if (absl::StartsWith(rest, "[")) return {};  // an IPv6 literal
  auto [host, port] = SplitHostPort(rest);
  if (port.empty()) port = "443";  // gRPC's default
  in_addr ipv4;
  if (host.empty() || inet_pton(AF_INET, host.c_str(), &ipv4) == 1) return {};
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (getaddrinfo(host.c_str(), port.c_str(), &hints, &found) != 0) return {};
  std::vector<std::string> addresses;
  for (const addrinfo* a = found; a != nullptr; a = a->ai_next) {
    char text[INET6_ADDRSTRLEN] = {};
    const void* address =
        a->ai_family == AF_INET
            ? static_cast<const void*>(&reinterpret_cast<const sockaddr_in*>(a->ai_addr)->sin_addr)
            : static_cast<const void*>(
                  &reinterpret_cast<const sockaddr_in6*>(a->ai_addr)->sin6_addr);
    if (inet_ntop(a->ai_family, address, text, sizeof(text)) != nullptr) addresses.push_back(text);
  }
  freeaddrinfo(found);
  std::sort(addresses.begin(), addresses.end());
  addresses.erase(std::unique(addresses.begin(), addresses.end()), addresses.end());
  return addresses;
}

void SetCallContext(grpc::ClientContext& context, const CallContext& call) {
  if (!call.request_id.empty()) context.AddMetadata("x-request-id", call.request_id);
  if (call.deadline.infinite()) return;
  const auto left = call.deadline.time_point() - Deadline::Clock::now();
  context.set_deadline(std::chrono::system_clock::now() +
                       std::chrono::duration_cast<std::chrono::system_clock::duration>(left));
}

absl::Status FromGrpcStatus(const grpc::Status& status, const char* method) {
  if (status.ok()) return absl::OkStatus();
  // gRPC and absl share the canonical code numbering. Application errors pass through verbatim
  // (a PDDL error keeps its "source:line:col:" prefix); transport failures say which call failed.
  const auto code = static_cast<absl::StatusCode>(status.error_code());
  switch (code) {
    case absl::StatusCode::kUnavailable:
    case absl::StatusCode::kDeadlineExceeded:
    case absl::StatusCode::kCancelled:
    case absl::StatusCode::kUnknown:
    case absl::StatusCode::kResourceExhausted:
      return absl::Status(code, absl::StrCat(method, ": ", status.error_message()));
    default:
      return absl::Status(code, status.error_message());
  }
}

}  // namespace symbolizer::client
