// Server credentials from files: plaintext, TLS (--tls_cert/--tls_key), mTLS (plus
// --tls_client_ca: clients must present a certificate that CA signed), and an optional bearer
// token (--auth_token_file) checked on every call before any service sees it.
#ifndef SYMBOLIZER_SERVER_COMMON_CREDENTIALS_H_
#define SYMBOLIZER_SERVER_COMMON_CREDENTIALS_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "grpcpp/security/auth_metadata_processor.h"
#include "grpcpp/security/server_credentials.h"
#include "server/common/metrics.h"

namespace symbolizer::server {

struct ServerSecurity {
  std::string tls_cert_file;       // PEM certificate chain of this server
  std::string tls_key_file;        // PEM private key of that certificate
  std::string tls_client_ca_file;  // PEM CA(s); set: require and verify client certificates
  std::string auth_token_file;     // the bearer token; set: calls need "authorization: Bearer T"
};

// INVALID_ARGUMENT for an incomplete combination (a key without a certificate, a client CA or a
// token without TLS: a bearer token must not cross the network in plaintext) or a file that
// cannot be read or is empty. Refused tokens are counted in `metrics` (which must outlive the
// credentials).
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(
    const ServerSecurity& security, Metrics& metrics);

// The bearer-token check. Health checks (grpc.health.v1.Health) pass without a token so
// orchestrator probes need no secret; they reveal only SERVING / NOT_SERVING.
class BearerTokenProcessor final : public grpc::AuthMetadataProcessor {
 public:
  BearerTokenProcessor(std::string token, Metrics& metrics)
      : expected_("Bearer " + std::move(token)), metrics_(metrics) {}
  bool IsBlocking() const override { return false; }
  grpc::Status Process(const InputMetadata& auth_metadata, grpc::AuthContext* context,
                       OutputMetadata* consumed_auth_metadata,
                       OutputMetadata* response_metadata) override;

 private:
  const std::string expected_;
  Metrics& metrics_;
};

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_COMMON_CREDENTIALS_H_
