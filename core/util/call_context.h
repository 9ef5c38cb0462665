// What a call made on someone's behalf carries: when it must stop, and the id of the request it
// serves (so a server's child calls log the id of the call they serve). Passed down explicitly
// by whoever serves a call; the remote ports send the id as `x-request-id` metadata.
#ifndef SYMBOLIZER_CORE_UTIL_CALL_CONTEXT_H_
#define SYMBOLIZER_CORE_UTIL_CALL_CONTEXT_H_

#include <string>
#include <utility>

#include "core/util/deadline.h"

namespace symbolizer {

struct CallContext {
  Deadline deadline = Deadline::Infinite();
  std::string request_id;  // "" when the call serves no identified request

  CallContext() = default;
  // Implicit: a caller that has only a deadline passes it where a CallContext is taken.
  CallContext(const Deadline& deadline) : deadline(deadline) {}
  CallContext(const Deadline& deadline, std::string request_id)
      : deadline(deadline), request_id(std::move(request_id)) {}

  // The same request under another deadline (e.g. one attempt's share of the call's time).
  CallContext Within(const Deadline& attempt) const { return CallContext(attempt, request_id); }
};

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_UTIL_CALL_CONTEXT_H_
