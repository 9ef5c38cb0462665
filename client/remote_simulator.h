// RemoteSimulator: core's SimulatorPort over one or more SimulatorService replicas (one channel
// per --sim address; a dns:/// address is itself balanced round robin by its channel).
//  - Fan-out: the SuccessorGenerator it hands out splits each Expand batch into up to
//    `max_in_flight` sub-batches, sends them to the replicas at once (round robin), and merges
//    the replies back in the batch's order, so the result is byte-identical to one in-process
//    Expand whatever the replicas' timing.
//  - Task keys: calls name the task by its content key (convert::TaskKey); the spec is resent
//    only to a replica that answers FAILED_PRECONDITION (it has not compiled the task yet). A
//    channel balances its calls over every server behind its name, so the resend may reach
//    another one: after such an answer the next kSpecCallsAfterMiss Expand calls on that
//    channel carry the spec too, and a server new behind the name learns the task at once.
//  - Fail-over: a call (or sub-batch) that fails with UNAVAILABLE, ABORTED, CANCELLED by the
//    server, or DEADLINE_EXCEEDED of its own attempt (capped by `attempt_timeout`) is retried on
//    the next replica; only when every replica has failed does the call fail. Nothing is re-sent
//    once the caller's deadline has passed, and nothing that failed for its own sake
//    (RESOURCE_EXHAUSTED, INVALID_ARGUMENT, ...) is re-sent at all.
//  - A replica that failed is down: no call goes to it (unless every replica is down) until a
//    health check answers, which a prober thread sends every `probe_interval`. So a stalled
//    replica costs one attempt, once, for every plan, not one per call. A replica whose attempt
//    the caller's own deadline ended is checked too, and is down if the check gets no answer.
//    Channels ping their servers (keepalive) while calls are open, so a stalled server fails a
//    long call (a Reset's compile) within seconds instead of holding it to its deadline.
//  - A replica named by DNS (Connect with a host name) is resolved again every
//    `resolve_interval`; when its addresses change, the replica gets a new channel, which
//    balances over all of them at once. gRPC itself re-resolves only when a connection closes,
//    so a server new behind the name waited for the servers' connection age to get calls.
//  - Deadlines and cancellation: every attempt gets the caller's remaining deadline (capped by
//    `attempt_timeout`); a search's CancellationFlag is polled while sub-batches are in flight,
//    which are then cancelled, so a cancelled search stops within ~10 ms.
//  - Observation: every attempt's outcome and every fail-over is reported, per replica, to the
//    options' ReplicaObserver (the planner counts them in its metrics).
// Replicas are stateless, so any of them can serve any call. Thread-safe.
#ifndef SYMBOLIZER_CLIENT_REMOTE_SIMULATOR_H_
#define SYMBOLIZER_CLIENT_REMOTE_SIMULATOR_H_

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "client/channel.h"
#include "client/simulator_client.h"
#include "core/successor/simulator_port.h"

namespace symbolizer::client {

// Told what happens on each replica, named by its address as configured (a bounded set, fit for
// a metric label). Called from the threads making the calls, so it must be thread-safe, and
// cheap: it runs on the search's path.
class ReplicaObserver {
 public:
  virtual ~ReplicaObserver() = default;
  // One attempt (of Reset, Step, Render, ListWorlds or one Expand sub-batch) on `replica` ended
  // with `code`: OK, FAILED_PRECONDITION when the replica asked for the task's spec, or the
  // failure that made the call move on (or fail).
  virtual void OnAttempt(const std::string& replica, absl::StatusCode code) = 0;
  // A call that failed on `from` worth retrying elsewhere is retried on `to` (which is `from`
  // again when every other replica is being passed over).
  virtual void OnFailover(const std::string& from, const std::string& to) = 0;
};

struct RemoteSimulatorOptions {
  // States per Expand call that searches are asked to send (SuccessorGenerator::preferred_batch).
  size_t batch_size = 64;
  // Sub-batches of one Expand call in flight at once (spread over the replicas).
  size_t max_in_flight = 4;
  // Fewest states worth a sub-batch of their own: smaller batches are not split further.
  size_t min_sub_batch = 16;
  // Split a batch only as far as pays, judged by what the search's calls have cost so far: one
  // more sub-batch must save more of the replicas' work than a call's overhead (ExpandCosts).
  // False: every batch is split as far as max_in_flight and min_sub_batch allow.
  bool split_by_cost = true;
  // Ask for successors as the atoms they flip against their parents (ExpandResponse.flips): a
  // 40-block successor is ~10 bytes instead of 424.
  bool successors_as_flips = true;
  // Longest one Expand, Step or Render attempt may take before it is retried elsewhere, so a
  // stalled replica costs seconds, not the plan; infinite: only the caller's deadline bounds it.
  absl::Duration attempt_timeout = absl::Seconds(5);
  // The same for Reset, which compiles the task (the simulator's --max_compile_seconds is 60).
  absl::Duration reset_attempt_timeout = absl::Seconds(65);
  // How often a down replica (and one suspected of stalling) is asked for its health, and how
  // long one such check may take.
  absl::Duration probe_interval = absl::Milliseconds(250);
  absl::Duration probe_timeout = absl::Seconds(1);
  // How often the addresses behind a replica's DNS name are looked up (Connect only).
  absl::Duration resolve_interval = absl::Seconds(2);
  // Compiled-task descriptions kept (atom/action counts for checking replies).
  size_t info_cache_capacity = 256;
  // How Connect's channels are secured (plaintext by default).
  ChannelSecurity security;
  // Told about every attempt and fail-over; may be null. Must outlive the simulator.
  ReplicaObserver* observer = nullptr;
};

// What one search's Expand calls have cost, from the replicas' own expand_seconds and the calls'
// wall times; negative until a call has said.
struct ExpandCosts {
  // The replicas' time per parent state.
  double seconds_per_state = -1;
  // A call's wall time beyond the replica's work: transport, serialisation, queueing.
  double call_overhead = -1;
  // Takes one call's figures: `states` parents, `wall` seconds, `expand` the replica's seconds
  // (0 from a replica that does not report it: ignored).
  void Record(size_t states, double wall, double expand);
};

class RemoteSimulator : public SimulatorPort {
 public:
  // Expand calls on a channel that carry the spec after one of its servers asked for it: enough
  // for a round robin over that many servers to reach the one that asked.
  static constexpr int kSpecCallsAfterMiss = 8;

  // INVALID_ARGUMENT without channels. `names` name the replicas for the observer (default:
  // "replica-0", "replica-1", ...).
  static absl::StatusOr<std::unique_ptr<RemoteSimulator>> Create(
      std::vector<std::shared_ptr<grpc::Channel>> channels, RemoteSimulatorOptions options = {},
      std::vector<std::string> names = {});
  // One channel per address (HOST:PORT or a gRPC target URI), each replica named by it.
  static absl::StatusOr<std::unique_ptr<RemoteSimulator>> Connect(
      const std::vector<std::string>& addresses, RemoteSimulatorOptions options = {});

  absl::StatusOr<ResetResult> Reset(const TaskSpec& spec, bool render,
                                    const CallContext& call) override;
  absl::StatusOr<std::unique_ptr<SuccessorGenerator>> Successors(
      const TaskSpec& spec, const CallContext& call, const CancellationFlag* cancel) override;
  absl::StatusOr<std::optional<State>> Step(const TaskSpec& spec, const State& state,
                                            ActionId action, const CallContext& call) override;
  absl::StatusOr<Observation> Render(const TaskSpec& spec, const State& state,
                                     const CallContext& call) override;
  // From a replica's ListWorlds.
  absl::StatusOr<std::string> BuiltinDomain(const std::string& world,
                                            const CallContext& call) override;

  // Prefer Create/Connect, which check the arguments and start the prober (without it, a down
  // replica stays down). `channels` must not be empty, and `names` has one name per channel.
  RemoteSimulator(std::vector<std::shared_ptr<grpc::Channel>> channels,
                  RemoteSimulatorOptions options, std::vector<std::string> names);
  // Stops the prober.
  ~RemoteSimulator() override;
  RemoteSimulator(const RemoteSimulator&) = delete;
  RemoteSimulator& operator=(const RemoteSimulator&) = delete;

  size_t num_replicas() const { return names_.size(); }
  // Whether `replica` is down: it failed, and no health check has answered since.
  bool down(size_t replica) const { return down_[replica].load(std::memory_order_relaxed); }
  const RemoteSimulatorOptions& options() const { return options_; }

  // What a generator needs to know about its task.
  struct TaskShape {
    TaskSpec spec;
    std::string key;             // convert::TaskKey(spec)
    convert::TaskBounds bounds;  // what every reply about the task must fit
  };
  // The fan-out described above: fills `out` with the successors of `states`, in order. The
  // calling thread drives the RPCs on `cq` (one queue per search, used by one thread at a time)
  // and keeps `costs` up to date.
  absl::Status ExpandBatch(const TaskShape& task, absl::Span<const StateView> states,
                           const CallContext& call, const CancellationFlag* cancel,
                           grpc::CompletionQueue& cq, ExpandCosts& costs, ExpandResult& out);
  // Sub-batches for a batch of `n` states: at most max_in_flight, each of at least
  // min_sub_batch states, and (split_by_cost) only as many as pay: the k-th part is added when
  // the work it takes off each call, n * seconds_per_state / (k (k - 1)), exceeds call_overhead.
  size_t SubBatches(size_t n, const ExpandCosts& costs) const;

 private:
  // The task's shape, from the cache or by a Reset.
  absl::StatusOr<TaskShape> ShapeOf(const TaskSpec& spec, const CallContext& call);
  // FAILED_PRECONDITION when a shape of the same spec is known and differs.
  absl::Status Remember(const TaskSpec& spec, const TaskInfo& info);

  // The first replica from `preferred` on (cyclically) that is not down, or `preferred` itself
  // when all are.
  size_t Pick(size_t preferred) const;
  void MarkFailed(size_t replica);
  void MarkHealthy(size_t replica);
  // Has the prober check `replica`, which is down if the check gets no answer.
  void Suspect(size_t replica);
  // What an attempt that ended with `status` says about its replica.
  void Judge(size_t replica, const absl::Status& status, const Deadline& deadline,
             const Deadline& attempt);
  // The prober thread: checks down and suspected replicas, and re-resolves DNS names, until the
  // simulator is destroyed.
  void Probe();
  // Gives each replica named by DNS whose addresses changed a new channel.
  void Reresolve();

  // One replica's channel and its client. Swapped whole when its name resolves anew; a call
  // holds the one it started on.
  struct Replica {
    std::shared_ptr<grpc::Channel> channel;
    std::unique_ptr<SimulatorClient> client;
  };
  std::shared_ptr<Replica> ReplicaAt(size_t r) const;
  // Tell the observer, if there is one.
  void ObserveAttempt(size_t replica, absl::StatusCode code) const;
  void ObserveFailover(size_t from, size_t to) const;
  // The caller's deadline capped by `timeout`.
  static Deadline AttemptDeadline(const Deadline& deadline, absl::Duration timeout);
  // Runs `call(client, attempt)` on one replica after another until it succeeds, fails with an
  // error worth no retry, or every replica has failed. Each attempt is the caller's request with
  // the caller's deadline capped by `timeout`.
  template <typename Call>
  auto WithFailover(const CallContext& caller, absl::Duration timeout, Call call);

  // Create's and Connect's work; `by_name`: the names are the targets, to be re-resolved.
  static absl::StatusOr<std::unique_ptr<RemoteSimulator>> Make(
      std::vector<std::shared_ptr<grpc::Channel>> channels, RemoteSimulatorOptions options,
      std::vector<std::string> names, bool by_name);

  RemoteSimulatorOptions options_;
  const std::vector<std::string> names_;  // one per replica
  mutable absl::Mutex replicas_mu_;
  std::vector<std::shared_ptr<Replica>> replicas_ ABSL_GUARDED_BY(replicas_mu_);
  // Whether the names are targets that may be re-resolved (Connect), and per replica the
  // addresses its name resolved to last (prober thread only).
  bool by_name_ = false;
  std::vector<std::vector<std::string>> resolved_;
  // Per replica: whether it is down, and whether the prober should check it.
  std::unique_ptr<std::atomic<bool>[]> down_;
  std::unique_ptr<std::atomic<bool>[]> suspect_;
  // Per replica: Expand calls still to carry the spec after a FAILED_PRECONDITION.
  std::unique_ptr<std::atomic<int>[]> spec_calls_left_;
  std::atomic<size_t> next_{0};
  absl::Mutex mu_;
  absl::flat_hash_map<uint64_t, TaskShape> shapes_ ABSL_GUARDED_BY(mu_);
  absl::Mutex probe_mu_;
  bool probe_wanted_ ABSL_GUARDED_BY(probe_mu_) = false;  // a replica is down or suspected
  bool stop_ ABSL_GUARDED_BY(probe_mu_) = false;
  std::thread prober_;
};

}  // namespace symbolizer::client

#endif  // SYMBOLIZER_CLIENT_REMOTE_SIMULATOR_H_
