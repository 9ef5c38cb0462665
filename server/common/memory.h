// How much memory this process may use, for the services' default bounds on a search.
#ifndef SYMBOLIZER_SERVER_COMMON_MEMORY_H_
#define SYMBOLIZER_SERVER_COMMON_MEMORY_H_

#include <cstdint>

namespace symbolizer::server {

// The machine's physical memory, or the memory limit of this process's cgroup (v2
// memory.max, v1 memory.limit_in_bytes) when lower: a container's limit, not its host's.
int64_t UsableMemoryBytes();

// A search bound of `bound` bytes, where a negative one means a share of UsableMemoryBytes(): half
// of it over `concurrent` searches, so that the searches a service runs at once fit together with
// room to spare. 0 means none.
int64_t SearchMemoryBound(int64_t bound, int concurrent);

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_COMMON_MEMORY_H_
