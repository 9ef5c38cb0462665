// TLS, mutual TLS and bearer tokens on real loopback servers (a simulator service behind
// ServerRunner, reached through client::MakeChannel): trusted clients get through, untrusted
// CAs, plaintext clients and missing client certificates are refused at the handshake, and a
// server with a token answers UNAUTHENTICATED to calls without the right one (health checks
// excepted). The certificates come from tests/server/make_test_certs.sh (a ctest fixture).
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "client/channel.h"
#include "client/simulator_client.h"
#include "grpc_health/v1/health.grpc.pb.h"
#include "gtest/gtest.h"
#include "server/common/metrics.h"
#include "tests/testing/in_process_simulator.h"
#include "tests/testing/metrics.h"

namespace symbolizer {
namespace {

std::string Tls(const std::string& name) { return absl::StrCat(SYMBOLIZER_TLS_DIR, "/", name); }

// A simulator service served with `security`.
class SecureServer : public testing::InProcessSimulator {
 public:
  explicit SecureServer(server::ServerSecurity security)
      : InProcessSimulator(WithSecurity(std::move(security))) {}

 private:
  static server::ServerOptions WithSecurity(server::ServerSecurity security) {
    server::ServerOptions options;
    options.security = std::move(security);
    return options;
  }
};

server::ServerSecurity ServerTls() {
  server::ServerSecurity s;
  s.tls_cert_file = Tls("server.pem");
  s.tls_key_file = Tls("server.key");
  return s;
}

client::ChannelSecurity ClientSecurity(client::ChannelSecurityFiles files) {
  absl::StatusOr<client::ChannelSecurity> security = client::LoadChannelSecurity(files);
  EXPECT_TRUE(security.ok()) << security.status();
  return security.ok() ? *security : client::ChannelSecurity();
}

client::ChannelSecurityFiles TrustingCa(const std::string& ca = "ca.pem") {
  client::ChannelSecurityFiles f;
  f.ca_file = Tls(ca);
  return f;
}

// The code of one real RPC (ListWorlds) over a channel with `security`.
absl::StatusCode ListWorldsCode(const std::string& address,
                                const client::ChannelSecurity& security) {
  client::SimulatorClient sim(client::MakeChannel(address, security));
  auto worlds = sim.ListWorlds(Deadline::In(absl::Seconds(10)));
  if (worlds.ok()) {
    EXPECT_FALSE(worlds->empty());
  }
  return worlds.status().code();
}

TEST(TlsTest, TrustedClientConnectsOthersAreRefused) {
  SecureServer server(ServerTls());
  ASSERT_TRUE(server.status().ok()) << server.status();
  EXPECT_EQ(ListWorldsCode(server.address(), ClientSecurity(TrustingCa())), absl::StatusCode::kOk);
  // The certificate names symbolizer.test too; the override checks that name instead.
  client::ChannelSecurityFiles by_name = TrustingCa();
  by_name.server_name = "symbolizer.test";
  EXPECT_EQ(ListWorldsCode(server.address(), ClientSecurity(by_name)), absl::StatusCode::kOk);
  client::ChannelSecurityFiles wrong_name = TrustingCa();
  wrong_name.server_name = "elsewhere.test";
  EXPECT_EQ(ListWorldsCode(server.address(), ClientSecurity(wrong_name)),
            absl::StatusCode::kUnavailable);
  // A client that trusts another CA, and a plaintext client, never get a call through.
  EXPECT_EQ(ListWorldsCode(server.address(), ClientSecurity(TrustingCa("other-ca.pem"))),
            absl::StatusCode::kUnavailable);
  EXPECT_EQ(ListWorldsCode(server.address(), client::ChannelSecurity()),
            absl::StatusCode::kUnavailable);
}

TEST(TlsTest, MutualTlsRequiresAClientCertificateFromTheCa) {
  server::ServerSecurity security = ServerTls();
  security.tls_client_ca_file = Tls("ca.pem");
  SecureServer server(security);
  ASSERT_TRUE(server.status().ok()) << server.status();
  client::ChannelSecurityFiles with_cert = TrustingCa();
  with_cert.cert_file = Tls("client.pem");
  with_cert.key_file = Tls("client.key");
  EXPECT_EQ(ListWorldsCode(server.address(), ClientSecurity(with_cert)), absl::StatusCode::kOk);
  EXPECT_EQ(ListWorldsCode(server.address(), ClientSecurity(TrustingCa())),
            absl::StatusCode::kUnavailable);
  client::ChannelSecurityFiles stranger = TrustingCa();
  stranger.cert_file = Tls("other-client.pem");
  stranger.key_file = Tls("other-client.key");
  EXPECT_EQ(ListWorldsCode(server.address(), ClientSecurity(stranger)),
            absl::StatusCode::kUnavailable);
}

TEST(TokenTest, MissingOrWrongTokenIsUnauthenticated) {
  server::ServerSecurity security = ServerTls();
  security.auth_token_file = Tls("token.txt");
  SecureServer server(security);
  ASSERT_TRUE(server.status().ok()) << server.status();
  ASSERT_EQ(testing::MetricValue(server.metrics(), "symbolizer_auth_failures_total"), 0);

  EXPECT_EQ(ListWorldsCode(server.address(), ClientSecurity(TrustingCa())),
            absl::StatusCode::kUnauthenticated);
  client::ChannelSecurityFiles wrong = TrustingCa();
  wrong.token_file = Tls("wrong-token.txt");
  EXPECT_EQ(ListWorldsCode(server.address(), ClientSecurity(wrong)),
            absl::StatusCode::kUnauthenticated);
  client::ChannelSecurityFiles right = TrustingCa();
  right.token_file = Tls("token.txt");
  EXPECT_EQ(ListWorldsCode(server.address(), ClientSecurity(right)), absl::StatusCode::kOk);

  // Probes need no token.
  auto health = grpc::health::v1::Health::NewStub(
      client::MakeChannel(server.address(), ClientSecurity(TrustingCa())));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(server::kSimulatorServiceName);
  grpc::health::v1::HealthCheckResponse response;
  grpc::Status status = health->Check(&context, request, &response);
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING);

  EXPECT_EQ(testing::MetricValue(server.metrics(), "symbolizer_auth_failures_total"), 2);
}

TEST(SecurityConfigTest, IncompleteOrUnreadableSettingsAreRefused) {
  server::ServerSecurity token_in_plaintext;
  token_in_plaintext.auth_token_file = Tls("token.txt");
  EXPECT_EQ(SecureServer(token_in_plaintext).status().code(), absl::StatusCode::kInvalidArgument);
  server::ServerSecurity key_only;
  key_only.tls_key_file = Tls("server.key");
  EXPECT_EQ(SecureServer(key_only).status().code(), absl::StatusCode::kInvalidArgument);
  server::ServerSecurity client_ca_only;
  client_ca_only.tls_client_ca_file = Tls("ca.pem");
  EXPECT_EQ(SecureServer(client_ca_only).status().code(), absl::StatusCode::kInvalidArgument);
  server::ServerSecurity missing = ServerTls();
  missing.tls_cert_file = Tls("no-such.pem");
  absl::Status status = SecureServer(missing).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("no-such.pem"), absl::string_view::npos) << status;

  client::ChannelSecurityFiles plaintext_token;
  plaintext_token.token_file = Tls("token.txt");
  EXPECT_EQ(client::LoadChannelSecurity(plaintext_token).status().code(),
            absl::StatusCode::kInvalidArgument);
  client::ChannelSecurityFiles cert_without_key = TrustingCa();
  cert_without_key.cert_file = Tls("client.pem");
  EXPECT_EQ(client::LoadChannelSecurity(cert_without_key).status().code(),
            absl::StatusCode::kInvalidArgument);
  client::ChannelSecurityFiles no_ca = TrustingCa("no-such-ca.pem");
  EXPECT_EQ(client::LoadChannelSecurity(no_ca).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace symbolizer
