#include "server/common/memory.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <string>

namespace symbolizer::server {
namespace {

// The number a cgroup file holds, or 0 ("max", absent, unreadable).
int64_t CgroupLimit(const char* path) {
  std::ifstream in(path);
  std::string text;
  if (!(in >> text) || text.empty() || text.find_first_not_of("0123456789") != std::string::npos ||
      text.size() > 18) {
    return 0;
  }
  return std::stoll(text);
}

}  // namespace

int64_t UsableMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGESIZE);
  int64_t bytes = pages > 0 && page_size > 0 ? int64_t{pages} * page_size : 0;
  for (const char* path :
       {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    const int64_t limit = CgroupLimit(path);
    if (limit > 0 && (bytes == 0 || limit < bytes)) bytes = limit;
  }
  return bytes;
}

int64_t SearchMemoryBound(int64_t bound, int concurrent) {
  if (bound >= 0) return bound;
  return UsableMemoryBytes() / 2 / std::max(concurrent, 1);
}

}  // namespace symbolizer::server
