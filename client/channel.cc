#include "client/channel.h"

#include <chrono>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace symbolizer::client {

std::shared_ptr<grpc::Channel> MakeChannel(const std::string& target, int max_message_bytes) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(max_message_bytes);
  args.SetMaxSendMessageSize(max_message_bytes);
  // A DNS name may stand for many replicas (a headless Service): spread calls over all of them.
  if (absl::StartsWith(target, "dns:///")) args.SetLoadBalancingPolicyName("round_robin");
  return grpc::CreateCustomChannel(target, grpc::InsecureChannelCredentials(), args);
}

void SetDeadline(grpc::ClientContext& context, const Deadline& deadline) {
  if (deadline.infinite()) return;
  const auto left = deadline.time_point() - Deadline::Clock::now();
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
