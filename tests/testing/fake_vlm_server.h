// A real HTTP/1.1 server on 127.0.0.1 (ephemeral port) for the grounding tests: it records every
// request and answers with whatever the test's handler returns (status, headers, body, delay), so
// the libcurl transport, the providers' wire formats, retries and deadlines are exercised over
// real sockets.
#ifndef SYMBOLIZER_TESTS_TESTING_FAKE_VLM_SERVER_H_
#define SYMBOLIZER_TESTS_TESTING_FAKE_VLM_SERVER_H_

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "absl/time/time.h"

namespace symbolizer::testing {

struct ReceivedRequest {
  std::string method;
  std::string path;
  std::vector<std::pair<std::string, std::string>> headers;  // names lower-cased
  std::string body;

  std::string Header(const std::string& name) const;
};

struct FakeResponse {
  int status = 200;
  std::vector<std::pair<std::string, std::string>> headers;
  std::string body;
  absl::Duration delay = absl::ZeroDuration();  // wait before answering
};

class FakeVlmServer {
 public:
  using Handler = std::function<FakeResponse(const ReceivedRequest&)>;

  explicit FakeVlmServer(Handler handler);
  ~FakeVlmServer();
  FakeVlmServer(const FakeVlmServer&) = delete;
  FakeVlmServer& operator=(const FakeVlmServer&) = delete;

  int port() const { return port_; }
  std::string url() const;  // "http://127.0.0.1:<port>"
  void set_handler(Handler handler);
  std::vector<ReceivedRequest> requests() const;
  int request_count() const;

 private:
  void Serve();
  void HandleConnection(int fd);

  int listen_fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  mutable std::mutex mu_;
  std::condition_variable stop_cv_;
  Handler handler_;
  std::vector<ReceivedRequest> requests_;
  std::thread thread_;
  std::vector<std::thread> connections_;  // touched by the accept thread only, then joined
};

}  // namespace symbolizer::testing

#endif  // SYMBOLIZER_TESTS_TESTING_FAKE_VLM_SERVER_H_
