// Search progress of a running plan on stderr: one line rewritten in place on a terminal, plain
// lines at most every `interval` otherwise (logs, CI), so short plans print nothing there.
#ifndef SYMBOLIZER_CLIENT_CLI_PROGRESS_H_
#define SYMBOLIZER_CLIENT_CLI_PROGRESS_H_

#include <cstdio>
#include <optional>
#include <string>

#include "absl/time/time.h"
#include "core/search/search.h"

namespace symbolizer::cli {

// "progress: expanded 1234, generated 5678, best goal count 2, elapsed 3.25s".
std::string ProgressLine(const SearchProgress& progress);

class ProgressPrinter {
 public:
  enum class Mode {
    kTerminal,  // one line, rewritten for every event and cleared by Finish
    kPeriodic,  // a plain line when `interval` of search time has passed since the last one
    kEvery,     // a plain line for every event
  };
  ProgressPrinter(std::FILE* out, Mode mode, absl::Duration interval);

  void Update(const SearchProgress& progress);
  // After the last event: clears the terminal line; in periodic mode prints the last event
  // when lines were printed but not that one, so a log ends with the final counts.
  void Finish();

 private:
  std::FILE* out_;
  Mode mode_;
  double interval_seconds_;
  double next_print_seconds_;
  bool printed_any_ = false;
  std::optional<SearchProgress> unprinted_;
};

}  // namespace symbolizer::cli

#endif  // SYMBOLIZER_CLIENT_CLI_PROGRESS_H_
