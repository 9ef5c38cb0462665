// The one mapping from absl::Status (core) to grpc::Status (wire), in TF Serving's ToGRPCStatus
// shape: the canonical code is kept, the message is truncated so a runaway error text cannot
// bloat a reply.
#ifndef SYMBOLIZER_SERVER_COMMON_STATUS_H_
#define SYMBOLIZER_SERVER_COMMON_STATUS_H_

#include "absl/status/status.h"
#include "grpcpp/support/status.h"

namespace symbolizer::server {

inline constexpr size_t kMaxStatusMessageBytes = 4096;

grpc::Status ToGrpcStatus(const absl::Status& status);

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_COMMON_STATUS_H_
