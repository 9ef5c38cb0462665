#include "server/common/worker_pool.h"

#include <algorithm>

namespace symbolizer::server {

WorkerPool::WorkerPool(int threads, int max_queued)
    : capacity_(static_cast<size_t>(std::max(1, threads)) +
                static_cast<size_t>(std::max(0, max_queued))) {
  threads = std::max(1, threads);
  threads_.reserve(threads);
  for (int i = 0; i < threads; ++i) threads_.emplace_back([this] { Work(); });
}

WorkerPool::~WorkerPool() {
  {
    absl::MutexLock lock(&mu_);
    stopping_ = true;
  }
  for (std::thread& t : threads_) t.join();
}

bool WorkerPool::TrySubmit(std::function<void()> job) {
  absl::MutexLock lock(&mu_);
  if (stopping_) return false;
  // Running plus waiting jobs never exceed workers + queue bound.
  if (running_ + queue_.size() >= capacity_) return false;
  queue_.push_back(std::move(job));
  return true;
}

bool WorkerPool::HasWorkOrStopping() const { return !queue_.empty() || stopping_; }

void WorkerPool::Work() {
  while (true) {
    std::function<void()> job;
    {
      absl::MutexLock lock(&mu_);
      mu_.Await(absl::Condition(this, &WorkerPool::HasWorkOrStopping));
      if (queue_.empty()) return;  // stopping, nothing left to run
      job = std::move(queue_.front());
      queue_.pop_front();
      ++running_;
    }
    job();
    absl::MutexLock lock(&mu_);
    --running_;
  }
}

}  // namespace symbolizer::server
