#pragma once
// A progress bar with the elapsed time and an ETA on stderr for long host runs: redrawn in place
// on a terminal, a line every quarter otherwise (so logs stay short). Silent for the first
// second, so that short runs print nothing.
#include <unistd.h>

#include <chrono>
#include <cstdio>

namespace dss::tools {

class ProgressBar {
 public:
  explicit ProgressBar(const char* label)
      : label_(label), tty_(isatty(STDERR_FILENO) != 0), start_(Clock::now()) {}

  void update(long done, long total) {
    if (total <= 0) return;
    const int percent = static_cast<int>(100 * done / total);
    const double elapsed_s = std::chrono::duration<double>(Clock::now() - start_).count();
    if (elapsed_s < kQuietS && done < total) return;
    if (elapsed_s < kQuietS && !shown_) return;  // finished before the bar was needed
    const double eta_s = done > 0 ? elapsed_s * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
    if (tty_) {
      if (percent == last_ && elapsed_s - last_draw_s_ < 1.0) return;
      constexpr int kWidth = 40;
      const int filled = percent * kWidth / 100;
      std::fprintf(stderr, "\r%s [%.*s%*s] %3d%% %ld/%ld %.0f s, ETA %.0f s ", label_, filled,
                   "########################################", kWidth - filled, "", percent, done,
                   total, elapsed_s, eta_s);
      if (done >= total) std::fputc('\n', stderr);
      std::fflush(stderr);
      last_draw_s_ = elapsed_s;
    } else if (!shown_ || percent / 25 != last_ / 25 || (done >= total && last_ != 100)) {
      std::fprintf(stderr, "%s %d%% (%ld/%ld) %.0f s, ETA %.0f s\n", label_, percent, done, total,
                   elapsed_s, eta_s);
    }
    shown_ = true;
    last_ = percent;
  }

 private:
  using Clock = std::chrono::steady_clock;
  static constexpr double kQuietS = 1.0;
  const char* label_;
  bool tty_;
  Clock::time_point start_;
  bool shown_ = false;
  int last_ = -1;
  double last_draw_s_ = -1.0;
};

}  // namespace dss::tools
