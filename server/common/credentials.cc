#include "server/common/credentials.h"

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/util/tls_files.h"
#include "server/common/metrics.h"

namespace symbolizer::server {
namespace {

// Same time whatever prefix matches, so the token cannot be guessed byte by byte.
bool ConstantTimeEquals(absl::string_view a, absl::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

}  // namespace

absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(
    const ServerSecurity& security, Metrics& metrics) {
  const bool tls = !security.tls_cert_file.empty() || !security.tls_key_file.empty();
  if (!tls) {
    if (!security.tls_client_ca_file.empty()) {
      return absl::InvalidArgumentError("--tls_client_ca needs --tls_cert and --tls_key");
    }
    if (!security.auth_token_file.empty()) {
      return absl::InvalidArgumentError(
          "--auth_token_file needs TLS (--tls_cert and --tls_key): a bearer token must not be "
          "sent in plaintext");
    }
    return grpc::InsecureServerCredentials();
  }
  if (security.tls_cert_file.empty() || security.tls_key_file.empty()) {
    return absl::InvalidArgumentError("TLS needs both --tls_cert and --tls_key");
  }
  absl::StatusOr<TlsMaterial> read = ReadTlsFiles({.ca_file = security.tls_client_ca_file,
                                                   .cert_file = security.tls_cert_file,
                                                   .key_file = security.tls_key_file,
                                                   .token_file = security.auth_token_file},
                                                  "TLS client CA");
  if (!read.ok()) return read.status();
  grpc::SslServerCredentialsOptions options;
  options.pem_key_cert_pairs.push_back(
      {.private_key = read->private_key, .cert_chain = read->cert_chain});
  if (!read->ca.empty()) {
    options.pem_root_certs = read->ca;
    options.client_certificate_request = GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
  }
  std::shared_ptr<grpc::ServerCredentials> credentials = grpc::SslServerCredentials(options);
  if (!read->token.empty()) {
    credentials->SetAuthMetadataProcessor(
        std::make_shared<BearerTokenProcessor>(read->token, metrics));
  }
  return credentials;
}

grpc::Status BearerTokenProcessor::Process(const InputMetadata& auth_metadata, grpc::AuthContext*,
                                           OutputMetadata* consumed, OutputMetadata*) {
  if (auto path = auth_metadata.find(":path"); path != auth_metadata.end()) {
    const absl::string_view p(path->second.data(), path->second.size());
    if (absl::StartsWith(p, "/grpc.health.v1.Health/")) return grpc::Status::OK;
  }
  auto [begin, end] = auth_metadata.equal_range("authorization");
  for (auto it = begin; it != end; ++it) {
    if (ConstantTimeEquals(absl::string_view(it->second.data(), it->second.size()), expected_)) {
      // Consumed: services never see the token.
      consumed->emplace(std::string(it->first.data(), it->first.size()),
                        std::string(it->second.data(), it->second.size()));
      return grpc::Status::OK;
    }
  }
  metrics_.RecordAuthFailure();
  return grpc::Status(
      grpc::StatusCode::UNAUTHENTICATED,
      begin == end ? "missing bearer token (authorization metadata)" : "wrong bearer token");
}

}  // namespace symbolizer::server
