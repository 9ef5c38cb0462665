// Deadline and cancellation, the two ways any long call in core may be told to stop.
// A Deadline is checked cheaply (one steady-clock read); callers check it every N units of work.
#ifndef SYMBOLIZER_CORE_UTIL_DEADLINE_H_
#define SYMBOLIZER_CORE_UTIL_DEADLINE_H_

#include <atomic>
#include <chrono>
#include <functional>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"

namespace symbolizer {

class Deadline {
 public:
  using Clock = std::chrono::steady_clock;

  // No deadline.
  static Deadline Infinite() { return Deadline(Clock::time_point::max()); }
  static Deadline In(absl::Duration d) {
    if (d == absl::InfiniteDuration()) return Infinite();
    return Deadline(Clock::now() + absl::ToChronoNanoseconds(d));
  }
  static Deadline At(Clock::time_point t) { return Deadline(t); }

  bool infinite() const { return at_ == Clock::time_point::max(); }
  bool Expired() const { return !infinite() && Clock::now() >= at_; }
  // Time left, never negative; InfiniteDuration() for an infinite deadline.
  absl::Duration Remaining() const {
    if (infinite()) return absl::InfiniteDuration();
    auto left = at_ - Clock::now();
    return left.count() <= 0 ? absl::ZeroDuration() : absl::FromChrono(left);
  }
  Clock::time_point time_point() const { return at_; }
  // The earlier of the two.
  Deadline Min(const Deadline& other) const { return at_ <= other.at_ ? *this : other; }

 private:
  explicit Deadline(Clock::time_point at) : at_(at) {}
  Clock::time_point at_;
};

// A cancellation flag shared between the caller (who sets it) and the worker (who polls it).
class CancellationFlag {
 public:
  void Cancel() { cancelled_.store(true, std::memory_order_relaxed); }
  bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> cancelled_{false};
};

// What long work (parsing, grounding, expanding) polls to know it must stop: the call's deadline
// and, optionally, a test for cancellation (a CancellationFlag, an RPC that was cancelled). Cheap
// to copy; the default never stops. Poll it every few thousand units of work, not per unit.
struct StopToken {
  Deadline deadline = Deadline::Infinite();
  std::function<bool()> cancelled;

  static StopToken Of(const Deadline& deadline, const CancellationFlag* flag) {
    StopToken stop{deadline, nullptr};
    if (flag != nullptr) stop.cancelled = [flag] { return flag->cancelled(); };
    return stop;
  }
  // OK while work may go on; else CANCELLED or DEADLINE_EXCEEDED "... while <what>".
  absl::Status Check(absl::string_view what) const {
    if (cancelled && cancelled())
      return absl::CancelledError(absl::StrCat("cancelled while ", what));
    if (deadline.Expired()) {
      return absl::DeadlineExceededError(absl::StrCat("deadline passed while ", what));
    }
    return absl::OkStatus();
  }
};

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_UTIL_DEADLINE_H_
