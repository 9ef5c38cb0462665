// How much memory this process may use, for the services' default bounds on a search.
#ifndef SYMBOLIZER_SERVER_COMMON_MEMORY_H_
#define SYMBOLIZER_SERVER_COMMON_MEMORY_H_

#include <cstdint>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace symbolizer::server {

// The machine's physical memory, or the memory limit of this process's cgroup (v2
// memory.max, v1 memory.limit_in_bytes) when lower: a container's limit, not its host's.
int64_t UsableMemoryBytes();

// A search bound of `bound` bytes, where a negative one means a share of UsableMemoryBytes(): half
// of it over `concurrent` searches, so that the searches a service runs at once fit together with
// room to spare. 0 means none.
int64_t SearchMemoryBound(int64_t bound, int concurrent);

// The bytes this process has resident now (/proc/self/statm); 0 where that cannot be read.
int64_t ResidentBytes();

// Admission control on memory: new work is refused while the process is resident above a share
// of its limit, so a burst of large requests is turned away with RESOURCE_EXHAUSTED instead of
// taking the process (and every plan in it) down.
class MemoryAdmission {
 public:
  // `limit_bytes`: the process's limit; negative: UsableMemoryBytes() (the container's limit in
  // a container); 0: no admission control. Work is refused above `share` of the limit.
  explicit MemoryAdmission(int64_t limit_bytes = -1, double share = 0.9);
  // OK, or RESOURCE_EXHAUSTED saying `what` was refused and why.
  absl::Status Admit(absl::string_view what) const;

 private:
  int64_t limit_;
  int64_t refuse_above_;
};

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_COMMON_MEMORY_H_
