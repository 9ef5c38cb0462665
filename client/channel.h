// Client-side plumbing shared by the typed clients: channels with our message-size limits, the
// core Deadline as a call deadline, and grpc::Status back to absl::Status.
#ifndef SYMBOLIZER_CLIENT_CHANNEL_H_
#define SYMBOLIZER_CLIENT_CHANNEL_H_

#include <memory>
#include <string>

#include "absl/status/status.h"
#include "core/util/deadline.h"
#include "grpcpp/grpcpp.h"

namespace symbolizer::client {

inline constexpr int kDefaultMaxMessageBytes = 256 << 20;

// An insecure channel to HOST:PORT (or any gRPC target URI such as dns:///name:port).
std::shared_ptr<grpc::Channel> MakeChannel(const std::string& target,
                                           int max_message_bytes = kDefaultMaxMessageBytes);

// Gives `context` the deadline (nothing for an infinite one).
void SetDeadline(grpc::ClientContext& context, const Deadline& deadline);

// The same code and message; for transport failures (UNAVAILABLE, DEADLINE_EXCEEDED, ...) the
// method name is prefixed to say which call failed.
absl::Status FromGrpcStatus(const grpc::Status& status, const char* method);

}  // namespace symbolizer::client

#endif  // SYMBOLIZER_CLIENT_CHANNEL_H_
