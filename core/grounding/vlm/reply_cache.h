// Content-addressed on-disk cache of VLM replies, so an evaluation rerun costs no VLM calls and
// is reproducible. The key is SHA-256 over the endpoint URL and the canonical request body (the
// API key travels in a header and is never part of it). Only replies the provider accepted are
// stored. Writes are atomic (temporary file, fsync, rename), so concurrent writers and crashes
// never leave a torn entry.
#ifndef SYMBOLIZER_CORE_GROUNDING_VLM_REPLY_CACHE_H_
#define SYMBOLIZER_CORE_GROUNDING_VLM_REPLY_CACHE_H_

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace symbolizer::vlm {

enum class CacheMode { kOff, kRecord, kReplay };

// "off", "record" or "replay"; INVALID_ARGUMENT otherwise.
absl::StatusOr<CacheMode> ParseCacheMode(absl::string_view mode);

// Lower-case hex SHA-256 of `data`.
std::string Sha256Hex(absl::string_view data);

class ReplyCache {
 public:
  // record: creates `dir` if needed; replay: `dir` must exist (NOT_FOUND otherwise).
  static absl::StatusOr<std::unique_ptr<ReplyCache>> Open(const std::string& dir, CacheMode mode);

  // Use Open(), which checks the directory.
  ReplyCache(std::string dir, CacheMode mode) : dir_(std::move(dir)), mode_(mode) {}

  CacheMode mode() const { return mode_; }
  const std::string& dir() const { return dir_; }
  static std::string Key(absl::string_view url, absl::string_view body);

  // The stored reply body for `key`, or nullopt. A corrupt entry is DATA_LOSS.
  absl::StatusOr<std::optional<std::string>> Lookup(const std::string& key) const;
  // Stores `reply_body` (atomically). FAILED_PRECONDITION in replay mode.
  absl::Status Store(const std::string& key, absl::string_view url, absl::string_view reply_body);

 private:
  std::string PathFor(const std::string& key) const;

  std::string dir_;
  CacheMode mode_;
  std::atomic<uint64_t> temp_counter_{0};
};

}  // namespace symbolizer::vlm

#endif  // SYMBOLIZER_CORE_GROUNDING_VLM_REPLY_CACHE_H_
