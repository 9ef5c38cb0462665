// Converters of the ExecutionService and Validate messages (core/execution <->
// symbolizer.v1). Kept apart from convert.h so only users of execution link
// core/execution.
#ifndef SYMBOLIZER_PROTO_CONVERT_EXECUTION_CONVERT_H_
#define SYMBOLIZER_PROTO_CONVERT_EXECUTION_CONVERT_H_

#include "absl/status/statusor.h"
#include "core/execution/replay.h"
#include "core/execution/session.h"
#include "symbolizer/v1/execution.pb.h"
#include "symbolizer/v1/planner.pb.h"

namespace symbolizer::convert {

// INVALID_ARGUMENT for a negative max_replans or an unknown scope.
absl::StatusOr<execution::MonitorOptions> FromProto(const v1::MonitorOptions& in);
void ToProto(const execution::MonitorOptions& in, v1::MonitorOptions* out);
// INVALID_ARGUMENT for a report with nothing seen and no action_failed.
absl::StatusOr<execution::StepReport> FromProto(const v1::StepReport& in);
void ToProto(const execution::SessionUpdate& in, v1::ExecuteResponse* out);
// The update a response describes (the `initial` plan is left out).
execution::SessionUpdate FromProto(const v1::ExecuteResponse& in);
v1::SessionStatus ToProto(execution::SessionStatus in);

// INVALID_ARGUMENT for a request without a start.
absl::StatusOr<execution::ValidateQuery> FromProto(const v1::ValidateRequest& in);
void ToProto(const execution::Validation& in, v1::ValidateResponse* out);

}  // namespace symbolizer::convert

#endif  // SYMBOLIZER_PROTO_CONVERT_EXECUTION_CONVERT_H_
