// The planner's readiness follows its upstreams. A thread asks each upstream's grpc.health.v1
// service in turn; the planner is ready when the grounder and at least one simulator replica
// answer SERVING (an upstream in the planner's own process is not watched: it is always there).
// The planner reports NOT_SERVING while it is not ready. A plan that arrives then waits for
// upstreams that have not served yet (bounded) instead of failing on its first call to them, and
// fails at once, saying which upstream is down and why, once they had served.
#ifndef SYMBOLIZER_SERVER_PLANNER_UPSTREAM_HEALTH_H_
#define SYMBOLIZER_SERVER_PLANNER_UPSTREAM_HEALTH_H_

#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "core/util/deadline.h"
#include "grpcpp/grpcpp.h"

namespace symbolizer::server {

struct UpstreamHealthOptions {
  // Empty: the grounder runs in-process.
  std::string grounder;
  // Empty: the simulator runs in-process. Otherwise ready when any one of them is.
  std::vector<std::string> simulators;
  // Time between checks while ready; while not ready it checks four times as often.
  absl::Duration interval = absl::Seconds(2);
  // How long one health check may take.
  absl::Duration check_timeout = absl::Seconds(1);
  // How long a plan waits for unready upstreams (within its own deadline) before it fails.
  absl::Duration max_wait = absl::Seconds(30);
};

class UpstreamHealth {
 public:
  // `on_check(ready, problems)` runs on the watcher thread after every round of checks
  // (`problems` names each upstream that is not serving, and why).
  UpstreamHealth(UpstreamHealthOptions options,
                 std::function<std::shared_ptr<grpc::Channel>(const std::string&)> make_channel,
                 std::function<void(bool ready, const std::string& problems)> on_check);
  // Stops the watcher.
  ~UpstreamHealth();
  UpstreamHealth(const UpstreamHealth&) = delete;
  UpstreamHealth& operator=(const UpstreamHealth&) = delete;

  bool ready() const;
  // OK once ready; UNAVAILABLE naming each upstream that is not serving, and why, when still
  // not ready at `deadline` or after max_wait, and at once when the upstreams were ready before
  // (they are down, not starting); CANCELLED when `cancel` (may be null) is set.
  absl::Status AwaitReady(const Deadline& deadline, const CancellationFlag* cancel) const;

 private:
  struct Upstream {
    std::string role;  // "grounder" or "simulator"
    std::string address;
    std::shared_ptr<grpc::Channel> channel;
  };
  void Run();
  bool ReadyLocked() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  std::string ProblemsLocked() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  const UpstreamHealthOptions options_;
  const std::function<void(bool, const std::string&)> on_check_;
  std::vector<Upstream> upstreams_;  // fixed at construction
  mutable absl::Mutex mu_;
  // Per upstream: why its last check failed; empty when it answered SERVING.
  std::vector<std::string> problems_ ABSL_GUARDED_BY(mu_);
  bool ready_ ABSL_GUARDED_BY(mu_) = false;
  bool served_ ABSL_GUARDED_BY(mu_) = false;  // ready at least once
  bool stop_ ABSL_GUARDED_BY(mu_) = false;
  std::thread watcher_;
};

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_PLANNER_UPSTREAM_HEALTH_H_
