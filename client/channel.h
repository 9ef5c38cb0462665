// Client-side plumbing shared by the typed clients: channels with our message-size limits and
// the transport security the deployment uses (TLS, mTLS, a bearer token), the core CallContext
// (deadline, request id) on each call, and grpc::Status back to absl::Status.
#ifndef SYMBOLIZER_CLIENT_CHANNEL_H_
#define SYMBOLIZER_CLIENT_CHANNEL_H_

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/strings/strip.h"
#include "absl/time/time.h"
#include "core/util/call_context.h"
#include "core/util/tls_files.h"
#include "grpcpp/grpcpp.h"

namespace symbolizer::client {

inline constexpr int kDefaultMaxMessageBytes = 256 << 20;

// How often a channel pings its server while it has calls open, and how long it waits for the
// answer before it fails them: what a stalled server costs a long call at most. Our servers
// accept pings this often (server/common/server_runner.cc).
inline constexpr absl::Duration kClientKeepaliveTime = absl::Seconds(2);
inline constexpr absl::Duration kClientKeepaliveTimeout = absl::Seconds(2);

// How a channel authenticates the server and itself (PEM contents, not paths).
struct ChannelSecurity {
  bool tls = false;
  std::string root_certs;  // CAs trusted for the server certificate; empty: system roots
  std::string cert_chain;  // client certificate (mutual TLS), with private_key
  std::string private_key;
  std::string server_name;   // name checked in the server certificate instead of the host
  std::string bearer_token;  // sent as "authorization: Bearer TOKEN" (TLS only)
};

// Paths as flags give them (ca_file: the server's CA; cert_file + key_file: a client
// certificate for mutual TLS; token_file: the bearer token); any TLS field set turns TLS on.
struct ChannelSecurityFiles : TlsFiles {
  std::string server_name;
  bool tls = false;  // TLS with the system roots even when no file is given
};

// INVALID_ARGUMENT for a file that cannot be read, a certificate without its key (or the other
// way round), or a token without TLS (it must not cross the network in plaintext).
absl::StatusOr<ChannelSecurity> LoadChannelSecurity(const ChannelSecurityFiles& files);

// A channel to HOST:PORT (or any gRPC target URI such as dns:///name:port), secured as
// `security` says (there is no process-wide default: whoever opens a channel says how).
std::shared_ptr<grpc::Channel> MakeChannel(const std::string& target,
                                           const ChannelSecurity& security = {},
                                           int max_message_bytes = kDefaultMaxMessageBytes);

// HOST and PORT of "HOST:PORT" (an IPv6 host loses its brackets); PORT is empty when there is
// no colon. Inline: the servers' plumbing uses it without linking the clients.
inline std::pair<std::string, std::string> SplitHostPort(absl::string_view address) {
  const size_t colon = address.rfind(':');
  if (colon == absl::string_view::npos) return {std::string(address), ""};
  absl::string_view host = address.substr(0, colon);
  if (absl::ConsumePrefix(&host, "[")) absl::ConsumeSuffix(&host, "]");
  return {std::string(host), std::string(address.substr(colon + 1))};
}

// The addresses a target's host name resolves to now (getaddrinfo, which reads /etc/hosts too),
// sorted: "HOST:PORT" and "dns:///HOST:PORT" are looked up; an IP literal, a unix socket or
// another scheme gives nothing, as does a name that does not resolve.
std::vector<std::string> ResolveNow(const std::string& target);

// Gives `context` the call's deadline (nothing for an infinite one) and its request id as
// `x-request-id` metadata (none when empty), so the server logs the id of the call it serves.
void SetCallContext(grpc::ClientContext& context, const CallContext& call);

// The same code and message; for transport failures (UNAVAILABLE, DEADLINE_EXCEEDED, ...) the
// method name is prefixed to say which call failed.
absl::Status FromGrpcStatus(const grpc::Status& status, const char* method);

}  // namespace symbolizer::client

#endif  // SYMBOLIZER_CLIENT_CHANNEL_H_
