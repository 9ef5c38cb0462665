#include "core/grounding/vlm/reply_cache.h"

#include <fcntl.h>
#include <openssl/evp.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "nlohmann/json.hpp"

namespace symbolizer::vlm {

using json = nlohmann::json;

absl::StatusOr<CacheMode> ParseCacheMode(absl::string_view mode) {
  if (mode == "off" || mode.empty()) return CacheMode::kOff;
  if (mode == "record") return CacheMode::kRecord;
  if (mode == "replay") return CacheMode::kReplay;
  return absl::InvalidArgumentError(
      absl::StrCat("unknown cache mode '", mode, "' (expected off, record or replay)"));
}

std::string Sha256Hex(absl::string_view data) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_Digest(data.data(), data.size(), digest, &length, EVP_sha256(), nullptr);
  return absl::BytesToHexString(absl::string_view(reinterpret_cast<const char*>(digest), length));
}

absl::StatusOr<std::unique_ptr<ReplyCache>> ReplyCache::Open(const std::string& dir,
                                                             CacheMode mode) {
  if (dir.empty()) return absl::InvalidArgumentError("cache directory is empty");
  std::error_code ec;
  if (mode == CacheMode::kRecord) {
    std::filesystem::create_directories(dir, ec);
    if (ec) {
      return absl::FailedPreconditionError(
          absl::StrCat("cannot create cache directory ", dir, ": ", ec.message()));
    }
  } else if (!std::filesystem::is_directory(dir, ec)) {
    return absl::NotFoundError(absl::StrCat("cache directory ", dir, " does not exist"));
  }
  return std::make_unique<ReplyCache>(dir, mode);
}

std::string ReplyCache::Key(absl::string_view url, absl::string_view body) {
  return Sha256Hex(absl::StrCat(url, "\n", body));
}

std::string ReplyCache::PathFor(const std::string& key) const {
  return absl::StrCat(dir_, "/", key.substr(0, 2), "/", key, ".json");
}

absl::StatusOr<std::optional<std::string>> ReplyCache::Lookup(const std::string& key) const {
  std::string path = PathFor(key);
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::optional<std::string>();
  std::stringstream ss;
  ss << in.rdbuf();
  json entry = json::parse(ss.str(), nullptr, false);
  if (entry.is_discarded() || !entry.is_object() || !entry.contains("reply") ||
      !entry["reply"].is_string()) {
    return absl::DataLossError(absl::StrCat("corrupt cache entry ", path));
  }
  return std::optional<std::string>(entry["reply"].get<std::string>());
}

absl::Status ReplyCache::Store(const std::string& key, absl::string_view url,
                               absl::string_view reply_body) {
  if (mode_ != CacheMode::kRecord) {
    return absl::FailedPreconditionError("the reply cache is not in record mode");
  }
  std::string final_path = PathFor(key);
  std::string folder = absl::StrCat(dir_, "/", key.substr(0, 2));
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return absl::InternalError(absl::StrCat("cannot create ", folder, ": ", ec.message()));
  std::string text =
      json{{"url", std::string(url)}, {"key", key}, {"reply", std::string(reply_body)}}.dump();
  // Unique per process and call, in the entry's own folder so rename() stays on one filesystem.
  std::string temp = absl::StrCat(final_path, ".tmp.", getpid(), ".", temp_counter_.fetch_add(1));
  int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0)
    return absl::InternalError(absl::StrCat("cannot write ", temp, ": ", std::strerror(errno)));
  size_t done = 0;
  while (done < text.size()) {
    ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(temp.c_str());
      return absl::InternalError(absl::StrCat("cannot write ", temp, ": ", why));
    }
    done += static_cast<size_t>(n);
  }
  bool synced = ::fsync(fd) == 0;
  bool closed = ::close(fd) == 0;
  if (!synced || !closed || std::rename(temp.c_str(), final_path.c_str()) != 0) {
    std::string why = std::strerror(errno);
    ::unlink(temp.c_str());
    return absl::InternalError(absl::StrCat("cannot store cache entry ", final_path, ": ", why));
  }
  return absl::OkStatus();
}

}  // namespace symbolizer::vlm
