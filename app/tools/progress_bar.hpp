#pragma once
// A progress bar on stderr for long host runs: redrawn in place on a terminal, a line every
// quarter otherwise (so logs stay short).
#include <unistd.h>

#include <cstdio>

namespace dss::tools {

class ProgressBar {
 public:
  explicit ProgressBar(const char* label) : label_(label), tty_(isatty(STDERR_FILENO) != 0) {}

  void update(long done, long total) {
    if (total <= 0) return;
    const int percent = static_cast<int>(100 * done / total);
    if (tty_) {
      if (percent == last_) return;
      constexpr int kWidth = 40;
      const int filled = percent * kWidth / 100;
      std::fprintf(stderr, "\r%s [%.*s%*s] %3d%% %ld/%ld", label_, filled,
                   "########################################", kWidth - filled, "", percent, done,
                   total);
      if (done >= total) std::fputc('\n', stderr);
      std::fflush(stderr);
    } else if (percent / 25 != last_ / 25 || (done >= total && last_ != 100)) {
      std::fprintf(stderr, "%s %d%% (%ld/%ld)\n", label_, percent, done, total);
    }
    last_ = percent;
  }

 private:
  const char* label_;
  bool tty_;
  int last_ = -1;
};

}  // namespace dss::tools
