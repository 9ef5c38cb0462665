#include "client/cli/progress.h"

#include "absl/strings/str_format.h"

namespace symbolizer::cli {

std::string ProgressLine(const SearchProgress& p) {
  return absl::StrFormat("progress: expanded %d, generated %d, best goal count %d, elapsed %.2fs",
                         p.expanded, p.generated, p.best_goal_count, p.elapsed_seconds);
}

ProgressPrinter::ProgressPrinter(std::FILE* out, Mode mode, absl::Duration interval)
    : out_(out),
      mode_(mode),
      interval_seconds_(absl::ToDoubleSeconds(interval)),
      next_print_seconds_(interval_seconds_) {}

void ProgressPrinter::Update(const SearchProgress& progress) {
  switch (mode_) {
    case Mode::kTerminal:
      // "\r" back to the line start, ESC[K clears what a longer previous line left.
      std::fprintf(out_, "\r%s\033[K", ProgressLine(progress).c_str());
      printed_any_ = true;
      break;
    case Mode::kPeriodic:
      if (progress.elapsed_seconds < next_print_seconds_) {
        unprinted_ = progress;
        return;
      }
      next_print_seconds_ = progress.elapsed_seconds + interval_seconds_;
      [[fallthrough]];
    case Mode::kEvery:
      std::fprintf(out_, "%s\n", ProgressLine(progress).c_str());
      printed_any_ = true;
      unprinted_.reset();
      break;
  }
  std::fflush(out_);
}

void ProgressPrinter::Finish() {
  if (mode_ == Mode::kTerminal && printed_any_) std::fprintf(out_, "\r\033[K");
  if (mode_ == Mode::kPeriodic && printed_any_ && unprinted_) {
    std::fprintf(out_, "%s\n", ProgressLine(*unprinted_).c_str());
  }
  unprinted_.reset();
  std::fflush(out_);
}

}  // namespace symbolizer::cli
