#include "server/common/memory.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "absl/strings/str_cat.h"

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

int64_t ResidentBytes() {
  std::ifstream in("/proc/self/statm");
  int64_t size = 0, resident = 0;
  if (!(in >> size >> resident)) return 0;
  return resident * sysconf(_SC_PAGESIZE);
}

MemoryAdmission::MemoryAdmission(int64_t limit_bytes, double share)
    : limit_(limit_bytes < 0 ? UsableMemoryBytes() : limit_bytes),
      refuse_above_(static_cast<int64_t>(static_cast<double>(limit_) * share)) {}

absl::Status MemoryAdmission::Admit(absl::string_view what) const {
  if (limit_ <= 0) return absl::OkStatus();
  const int64_t resident = ResidentBytes();
  if (resident <= refuse_above_) return absl::OkStatus();
  return absl::ResourceExhaustedError(
      absl::StrCat(what, " refused: the process holds ", resident >> 20, " MB, near its limit of ",
                   limit_ >> 20, " MB (--max_memory_mb); retry later"));
}

}  // namespace symbolizer::server
