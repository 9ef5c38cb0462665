// ExecutionClient: one ExecutionService session as typed calls: Open sends the
// start message and returns the first response, Report / Stop one exchange
// each, and the stream ends on its own after a final response (status !=
// RUNNING); the call's status is then OK. Errors of the call (INVALID_ARGUMENT,
// RESOURCE_EXHAUSTED, DEADLINE_EXCEEDED, ...) come back as the status of the
// exchange that met them. Not thread-safe: one controller drives one session.
#ifndef SYMBOLIZER_CLIENT_EXECUTION_CLIENT_H_
#define SYMBOLIZER_CLIENT_EXECUTION_CLIENT_H_

#include <memory>

#include "absl/status/statusor.h"
#include "core/util/call_context.h"
#include "symbolizer/v1/execution.grpc.pb.h"

namespace symbolizer::client {

class ExecutionClient {
 public:
  // `call.deadline` bounds the whole session; `call.request_id` names it.
  ExecutionClient(std::shared_ptr<grpc::Channel> channel, const CallContext& call);
  ~ExecutionClient();  // cancels a session still open

  absl::StatusOr<v1::ExecuteResponse> Open(const v1::StartSession& start);
  absl::StatusOr<v1::ExecuteResponse> Report(const v1::StepReport& report);
  absl::StatusOr<v1::ExecuteResponse> Stop(const std::string& reason);

 private:
  absl::StatusOr<v1::ExecuteResponse> Exchange(const v1::ExecuteRequest& request);
  absl::Status Close();

  std::unique_ptr<v1::ExecutionService::Stub> stub_;
  grpc::ClientContext context_;
  std::unique_ptr<grpc::ClientReaderWriter<v1::ExecuteRequest, v1::ExecuteResponse>> stream_;
  bool closed_ = false;
};

}  // namespace symbolizer::client

#endif  // SYMBOLIZER_CLIENT_EXECUTION_CLIENT_H_
