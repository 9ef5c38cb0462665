// bench_load: load test of the planner. `--concurrency` threads each issue Plan calls back to back
// for `--seconds`, against `--planner ADDR` (a running deployment) or, without it, against the
// three services started in this process on loopback (server::EmbeddedServices, the CLI's
// embedded mode). Prints throughput, p50/p95/p99 latency (calls finished after `--warmup`),
// errors by gRPC code, outcomes, and the resident set size (VmRSS) at start, after warm-up (the
// steady state) and at the end: of this process in-process, of `--server_pids` otherwise.
//
//   bench_load [--planner ADDR] [--server_pids 1,2,3] [--concurrency 64] [--seconds 60]
//              [--warmup 10] [--problem blocks/problem1.pddl] [--call_deadline 60]
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/status/status.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "absl/synchronization/mutex.h"
#include "client/channel.h"
#include "client/planner_client.h"
#include "server/embedded/embedded_services.h"

ABSL_FLAG(std::string, planner, "", "planner address; empty: start the services in-process");
ABSL_FLAG(std::vector<std::string>, server_pids, {},
          "with --planner: pids of the server processes whose RSS to report");
ABSL_FLAG(int, concurrency, 64, "Plan calls in flight");
ABSL_FLAG(double, seconds, 60, "length of the run, seconds (warm-up included)");
ABSL_FLAG(double, warmup, 10, "seconds before latencies count and the steady-state RSS is taken");
ABSL_FLAG(std::string, problem, "blocks/problem1.pddl",
          "PDDLGym problem relative to the shared data folder (domain: <folder>.pddl)");
ABSL_FLAG(std::string, engine, "", "search engine (default: the planner's)");
ABSL_FLAG(double, call_deadline, 60, "deadline of each Plan call, seconds");
ABSL_FLAG(int, max_concurrent_plans, 4, "in-process planner: plans that run at once");
ABSL_FLAG(int, expand_in_flight, 4, "in-process planner: Expand sub-batches in flight at once");

namespace symbolizer {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

bool Slurp(const std::string& path, std::string* out) {
  std::ifstream in(path);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  *out = s.str();
  return true;
}

// VmRSS of `pid` in kB, -1 if unreadable (process gone).
long RssKb(const std::string& pid) {
  std::ifstream in("/proc/" + pid + "/status");
  std::string line;
  while (std::getline(in, line)) {
    absl::string_view rest = line;
    if (!absl::ConsumePrefix(&rest, "VmRSS:")) continue;
    rest = absl::StripAsciiWhitespace(rest);
    absl::ConsumeSuffix(&rest, "kB");
    long kb = 0;
    if (absl::SimpleAtoi(absl::StripAsciiWhitespace(rest), &kb)) return kb;
  }
  return -1;
}

// The summed RSS of `pids` in kB (-1 when any is unreadable), and each on its own.
std::string RssLine(const std::vector<std::string>& pids, long* total) {
  std::vector<std::string> parts;
  *total = 0;
  for (const std::string& pid : pids) {
    const long kb = RssKb(pid);
    if (kb < 0) *total = -1;
    if (*total >= 0) *total += kb;
    parts.push_back(pid + ":" + (kb < 0 ? std::string("?") : std::to_string(kb / 1024) + "MB"));
  }
  return absl::StrJoin(parts, " ");
}

struct Sample {
  double finished_at;  // seconds since the start of the run
  double latency;      // seconds
  absl::StatusCode code;
  int outcome;  // v1::Outcome, when code is OK
};

double Percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0;
  const size_t i = std::min(sorted.size() - 1, static_cast<size_t>(p * sorted.size()));
  return sorted[i];
}

int Main(int argc, char** argv) {
  absl::ParseCommandLine(argc, argv);
  const int concurrency = absl::GetFlag(FLAGS_concurrency);
  const double seconds = absl::GetFlag(FLAGS_seconds);
  const double warmup = absl::GetFlag(FLAGS_warmup);
  if (concurrency < 1 || seconds <= 0 || warmup < 0 || warmup >= seconds) {
    std::fprintf(stderr, "bench_load: need --concurrency >= 1 and 0 <= --warmup < --seconds\n");
    return 2;
  }
  const std::string data = std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/";
  const std::string problem = absl::GetFlag(FLAGS_problem);
  v1::PlanRequest request;
  request.set_world("pddl");
  request.set_engine(absl::GetFlag(FLAGS_engine));
  if (!Slurp(data + problem.substr(0, problem.find('/')) + ".pddl",
             request.mutable_domain_pddl()) ||
      !Slurp(data + problem, request.mutable_problem_pddl())) {
    std::fprintf(stderr, "bench_load: cannot read %s (or its domain) under %s\n", problem.c_str(),
                 data.c_str());
    return 2;
  }

  // The planner: given, or the three services in this process.
  std::string address = absl::GetFlag(FLAGS_planner);
  std::vector<std::string> pids = absl::GetFlag(FLAGS_server_pids);
  std::unique_ptr<server::EmbeddedServices> services;
  if (address.empty()) {
    server::EmbeddedOptions options;
    options.planner.max_concurrent_plans = absl::GetFlag(FLAGS_max_concurrent_plans);
    options.expand_in_flight = static_cast<size_t>(absl::GetFlag(FLAGS_expand_in_flight));
    // Every bench call may wait: the queue bound is not what is measured here.
    options.planner.max_queued_plans = concurrency;
    absl::StatusOr<std::unique_ptr<server::EmbeddedServices>> started =
        server::EmbeddedServices::Start(options);
    if (!started.ok()) {
      std::fprintf(stderr, "bench_load: %s\n", started.status().ToString().c_str());
      return 1;
    }
    services = *std::move(started);
    address = services->planner_address();
    pids = {std::to_string(getpid())};
  }
  std::printf(
      "bench_load: %d concurrent Plan calls for %.0f s (warm-up %.0f s) on %s, "
      "planner %s (%s)\n",
      concurrency, seconds, warmup, problem.c_str(), address.c_str(),
      services ? "in-process" : "remote");

  long rss_start = 0;
  std::printf("RSS at start: %s\n", RssLine(pids, &rss_start).c_str());

  client::PlannerClient planner(client::MakeChannel(address));
  const Clock::time_point start = Clock::now();
  const Clock::time_point stop =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  const absl::Duration call_deadline = absl::Seconds(absl::GetFlag(FLAGS_call_deadline));

  absl::Mutex mu;
  std::vector<Sample> samples;  // guarded by mu
  std::vector<std::thread> workers;
  for (int w = 0; w < concurrency; ++w) {
    workers.emplace_back([&] {
      std::vector<Sample> mine;
      while (Clock::now() < stop) {
        const Clock::time_point t0 = Clock::now();
        absl::StatusOr<v1::PlanResponse> r = planner.Plan(request, Deadline::In(call_deadline));
        const Clock::time_point t1 = Clock::now();
        mine.push_back({Seconds(t1 - start), Seconds(t1 - t0), r.status().code(),
                        r.ok() ? static_cast<int>(r->outcome()) : 0});
      }
      absl::MutexLock lock(&mu);
      samples.insert(samples.end(), mine.begin(), mine.end());
    });
  }

  // RSS once a second; the steady state is the first sample after the warm-up.
  long rss_steady = -1;
  long rss_peak = 0;
  std::string steady_line;
  while (Clock::now() < stop) {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    long total = 0;
    std::string line = RssLine(pids, &total);
    rss_peak = std::max(rss_peak, total);
    if (rss_steady < 0 && Seconds(Clock::now() - start) >= warmup) {
      rss_steady = total;
      steady_line = line;
    }
  }
  for (std::thread& t : workers) t.join();
  const double elapsed = Seconds(Clock::now() - start);
  long rss_end = 0;
  const std::string end_line = RssLine(pids, &rss_end);

  std::map<absl::StatusCode, long> errors;
  std::map<int, long> outcomes;
  std::vector<double> latencies;
  long measured = 0;
  for (const Sample& s : samples) {
    if (s.code != absl::StatusCode::kOk) {
      ++errors[s.code];
    } else {
      ++outcomes[s.outcome];
    }
    // Latencies and throughput of the calls that finished after the warm-up.
    if (s.finished_at >= warmup) {
      ++measured;
      if (s.code == absl::StatusCode::kOk) latencies.push_back(s.latency);
    }
  }
  std::sort(latencies.begin(), latencies.end());
  long num_errors = 0;
  for (const auto& [code, n] : errors) num_errors += n;

  std::printf("calls: %zu in %.1f s (%ld after warm-up)\n", samples.size(), elapsed, measured);
  std::printf("throughput after warm-up: %.1f plans/s\n",
              measured / std::max(1e-9, elapsed - warmup));
  std::printf("latency after warm-up (ms): p50 %.1f  p95 %.1f  p99 %.1f  max %.1f\n",
              1000 * Percentile(latencies, 0.50), 1000 * Percentile(latencies, 0.95),
              1000 * Percentile(latencies, 0.99),
              1000 * (latencies.empty() ? 0 : latencies.back()));
  std::printf("errors: %ld", num_errors);
  for (const auto& [code, n] : errors) {
    std::printf("  %s %ld", absl::StatusCodeToString(code).c_str(), n);
  }
  std::printf("\noutcomes:");
  for (const auto& [outcome, n] : outcomes) {
    std::printf("  %s %ld", v1::Outcome_Name(static_cast<v1::Outcome>(outcome)).c_str(), n);
  }
  std::printf("\nRSS after warm-up (steady state): %s\n", steady_line.c_str());
  std::printf("RSS at end: %s\n", end_line.c_str());
  if (rss_steady > 0 && rss_end > 0) {
    std::printf(
        "RSS total: start %ld MB, steady %ld MB, peak %ld MB, end %ld MB "
        "(end/steady %+.1f%%)\n",
        rss_start / 1024, rss_steady / 1024, rss_peak / 1024, rss_end / 1024,
        100.0 * (rss_end - rss_steady) / rss_steady);
  }
  return num_errors == 0 ? 0 : 1;
}

}  // namespace
}  // namespace symbolizer

int main(int argc, char** argv) { return symbolizer::Main(argc, argv); }
