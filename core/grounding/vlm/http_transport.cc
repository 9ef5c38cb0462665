#include "core/grounding/vlm/http_transport.h"

#include <curl/curl.h>

#include <algorithm>
#include <cstdint>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"

namespace symbolizer::vlm {

std::string HttpResponse::Header(absl::string_view name) const {
  std::string lower = absl::AsciiStrToLower(name);
  for (const auto& [key, value] : headers) {
    if (key == lower) return value;
  }
  return "";
}

namespace {

size_t WriteBody(char* data, size_t size, size_t count, void* user) {
  static_cast<std::string*>(user)->append(data, size * count);
  return size * count;
}

size_t WriteHeader(char* data, size_t size, size_t count, void* user) {
  auto* response = static_cast<HttpResponse*>(user);
  absl::string_view line(data, size * count);
  // A new status line (after a redirect or a 100 Continue) starts a new header block.
  if (absl::StartsWith(line, "HTTP/")) {
    response->headers.clear();
    return size * count;
  }
  size_t colon = line.find(':');
  if (colon != absl::string_view::npos) {
    response->headers.emplace_back(
        absl::AsciiStrToLower(absl::StripAsciiWhitespace(line.substr(0, colon))),
        std::string(absl::StripAsciiWhitespace(line.substr(colon + 1))));
  }
  return size * count;
}

// Frees curl's handles on every return path.
struct EasyDeleter {
  void operator()(CURL* curl) const { curl_easy_cleanup(curl); }
};
struct SlistDeleter {
  void operator()(curl_slist* list) const { curl_slist_free_all(list); }
};

class CurlTransport : public HttpTransport {
 public:
  // Reference-counted by libcurl (thread-safe since 7.84), so every transport may call it.
  CurlTransport() { curl_global_init(CURL_GLOBAL_DEFAULT); }
  ~CurlTransport() override { curl_global_cleanup(); }

  absl::StatusOr<HttpResponse> Post(const HttpRequest& request, absl::Duration timeout) override {
    std::unique_ptr<CURL, EasyDeleter> curl(curl_easy_init());
    if (curl == nullptr) return absl::InternalError("curl_easy_init failed");
    curl_slist* raw_list = nullptr;
    for (const auto& [key, value] : request.headers) {
      raw_list = curl_slist_append(raw_list, absl::StrCat(key, ": ", value).c_str());
    }
    // No "Expect: 100-continue" round trip for large bodies.
    raw_list = curl_slist_append(raw_list, "Expect:");
    std::unique_ptr<curl_slist, SlistDeleter> list(raw_list);

    HttpResponse response;
    CURL* h = curl.get();
    curl_easy_setopt(h, CURLOPT_URL, request.url.c_str());
    curl_easy_setopt(h, CURLOPT_POST, 1L);
    curl_easy_setopt(h, CURLOPT_POSTFIELDS, request.body.data());
    curl_easy_setopt(h, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(request.body.size()));
    curl_easy_setopt(h, CURLOPT_HTTPHEADER, list.get());
    curl_easy_setopt(h, CURLOPT_WRITEFUNCTION, WriteBody);
    curl_easy_setopt(h, CURLOPT_WRITEDATA, &response.body);
    curl_easy_setopt(h, CURLOPT_HEADERFUNCTION, WriteHeader);
    curl_easy_setopt(h, CURLOPT_HEADERDATA, &response);
    curl_easy_setopt(h, CURLOPT_NOSIGNAL, 1L);  // no SIGALRM in multi-threaded servers
    curl_easy_setopt(h, CURLOPT_ACCEPT_ENCODING, "");
    if (timeout != absl::InfiniteDuration()) {
      // At least 1 ms: 0 would mean "no timeout" to curl.
      long ms = static_cast<long>(
          std::clamp<int64_t>(absl::ToInt64Milliseconds(timeout), 1, int64_t{24} * 3600 * 1000));
      curl_easy_setopt(h, CURLOPT_TIMEOUT_MS, ms);
      curl_easy_setopt(h, CURLOPT_CONNECTTIMEOUT_MS, std::min(ms, 10000L));
    }
    CURLcode code = curl_easy_perform(h);
    if (code != CURLE_OK) {
      std::string what = absl::StrCat("POST ", request.url, ": ", curl_easy_strerror(code));
      switch (code) {
        case CURLE_OPERATION_TIMEDOUT:
          return absl::DeadlineExceededError(what);
        case CURLE_URL_MALFORMAT:
        case CURLE_UNSUPPORTED_PROTOCOL:
          return absl::InvalidArgumentError(what);
        default:
          return absl::UnavailableError(what);
      }
    }
    long status = 0;
    curl_easy_getinfo(h, CURLINFO_RESPONSE_CODE, &status);
    response.status = static_cast<int>(status);
    return response;
  }
};

}  // namespace

std::unique_ptr<HttpTransport> MakeCurlTransport() { return std::make_unique<CurlTransport>(); }

}  // namespace symbolizer::vlm
