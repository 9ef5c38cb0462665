#include "client/execution_client.h"

#include "client/channel.h"

namespace symbolizer::client {

ExecutionClient::ExecutionClient(std::shared_ptr<grpc::Channel> channel, const CallContext& call)
    : stub_(v1::ExecutionService::NewStub(std::move(channel))) {
  SetCallContext(context_, call);
  stream_ = stub_->Execute(&context_);
}

ExecutionClient::~ExecutionClient() {
  if (!closed_) {
    context_.TryCancel();
    stream_->Finish().ok();
  }
}

absl::StatusOr<v1::ExecuteResponse> ExecutionClient::Open(const v1::StartSession& start) {
  v1::ExecuteRequest request;
  *request.mutable_start() = start;
  return Exchange(request);
}

absl::StatusOr<v1::ExecuteResponse> ExecutionClient::Report(const v1::StepReport& report) {
  v1::ExecuteRequest request;
  *request.mutable_report() = report;
  return Exchange(request);
}

absl::StatusOr<v1::ExecuteResponse> ExecutionClient::Stop(const std::string& reason) {
  v1::ExecuteRequest request;
  request.mutable_stop()->set_reason(reason);
  return Exchange(request);
}

absl::Status ExecutionClient::Close() {
  closed_ = true;
  stream_->WritesDone();
  return FromGrpcStatus(stream_->Finish(), "Execute");
}

absl::StatusOr<v1::ExecuteResponse> ExecutionClient::Exchange(const v1::ExecuteRequest& request) {
  if (closed_) return absl::FailedPreconditionError("the session has ended");
  v1::ExecuteResponse response;
  if (!stream_->Write(request) || !stream_->Read(&response)) {
    absl::Status status = Close();
    if (status.ok()) status = absl::UnavailableError("the stream ended without a response");
    return status;
  }
  if (response.status() != v1::SESSION_STATUS_RUNNING) {
    absl::Status status = Close();
    if (!status.ok()) return status;
  }
  return response;
}

}  // namespace symbolizer::client
