// A fixed set of worker threads with a bounded queue, so long work (a whole Plan) runs off the
// gRPC threads and excess load is refused (RESOURCE_EXHAUSTED) instead of piling up.
#ifndef SYMBOLIZER_SERVER_COMMON_WORKER_POOL_H_
#define SYMBOLIZER_SERVER_COMMON_WORKER_POOL_H_

#include <deque>
#include <functional>
#include <thread>
#include <vector>

#include "absl/synchronization/mutex.h"

namespace symbolizer::server {

class WorkerPool {
 public:
  // `threads` >= 1 workers; at most `max_queued` jobs wait for a free worker.
  WorkerPool(int threads, int max_queued);
  // Runs every queued job, then joins the workers.
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // False (and `job` is dropped) when every worker is busy and the queue is full.
  bool TrySubmit(std::function<void()> job);

 private:
  void Work();
  bool HasWorkOrStopping() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  const size_t capacity_;  // workers + queue bound
  absl::Mutex mu_;
  std::deque<std::function<void()>> queue_ ABSL_GUARDED_BY(mu_);
  size_t running_ ABSL_GUARDED_BY(mu_) = 0;
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  std::vector<std::thread> threads_;
};

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_COMMON_WORKER_POOL_H_
