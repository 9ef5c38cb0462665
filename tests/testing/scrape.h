// Scraping a server's /metrics over HTTP, as Prometheus does, and reading series out of the
// text format: for tests of binaries (whose Metrics object is in another process).
#ifndef SYMBOLIZER_TESTS_TESTING_SCRAPE_H_
#define SYMBOLIZER_TESTS_TESTING_SCRAPE_H_

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"

namespace symbolizer::testing {

// GET http://127.0.0.1:port/path over a plain socket; the body ("" on failure).
inline std::string HttpGet(int port, const std::string& path) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return "";
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string response;
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0) {
    const std::string request =
        absl::StrCat("GET ", path, " HTTP/1.0\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
    if (write(fd, request.data(), request.size()) == static_cast<ssize_t>(request.size())) {
      char buffer[8192];
      ssize_t n;
      while ((n = read(fd, buffer, sizeof(buffer))) > 0) response.append(buffer, n);
    }
  }
  close(fd);
  if (!absl::StartsWith(response, "HTTP/1.") ||
      !absl::StrContains(response.substr(0, 20), " 200")) {
    return "";
  }
  const size_t body = response.find("\r\n\r\n");
  return body == std::string::npos ? "" : response.substr(body + 4);
}

// The value of the series `name` whose labels include every one of `labels` (each
// `key="value"`), summed over matching series; -1 when none matches.
inline double SeriesValue(const std::string& text, const std::string& name,
                          const std::vector<std::string>& labels = {}) {
  double sum = 0;
  bool found = false;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    if (line.empty() || line[0] == '#') continue;
    const size_t end_of_name = line.find_first_of("{ ");
    if (end_of_name == absl::string_view::npos || line.substr(0, end_of_name) != name) continue;
    const size_t space = line.rfind(' ');
    const absl::string_view series = line.substr(0, space);
    bool all = true;
    for (const std::string& l : labels) all = all && absl::StrContains(series, l);
    double value = 0;
    if (all && absl::SimpleAtod(line.substr(space + 1), &value)) {
      sum += value;
      found = true;
    }
  }
  return found ? sum : -1;
}

}  // namespace symbolizer::testing

#endif  // SYMBOLIZER_TESTS_TESTING_SCRAPE_H_
