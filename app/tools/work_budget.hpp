#pragma once
// The most work one run of dss simulate, montecarlo or demo starts without --force
// (docs/host-inputs.md): option values inside their --help ranges can still multiply to hours,
// or to a log larger than memory. The estimate is printed whenever it is above a few seconds.
#include <cstdio>

namespace dss::tools {

inline constexpr double kMaxWorkSeconds = 600.0;       // estimated run time
inline constexpr double kMaxOutputBytes = 1024.0 * 1024.0 * 1024.0;  // held in memory, then written

struct WorkEstimate {
  double items = 0.0;          // frames or solves
  const char* item_name = "";  // "frames", "solves"
  double seconds = 0.0;        // on this machine's class of core, all threads
  double output_bytes = 0.0;
};

// Prints the estimate when it is long; false (with the reason) when it is over a limit and
// `force` is not set.
inline bool work_allowed(const char* tool, const WorkEstimate& w, bool force) {
  const bool too_long = w.seconds > kMaxWorkSeconds;
  const bool too_big = w.output_bytes > kMaxOutputBytes;
  if (w.seconds > 5.0 || too_big) {
    std::fprintf(stderr, "%s: estimate: %.3g %s, about %.0f s, %.3g MB of output\n", tool, w.items,
                 w.item_name, w.seconds, w.output_bytes / 1e6);
  }
  if ((too_long || too_big) && !force) {
    std::fprintf(stderr,
                 "%s: refused: more than %.0f s or %.0f MB; reduce the run or add --force\n",
                 tool, kMaxWorkSeconds, kMaxOutputBytes / 1e6);
    return false;
  }
  return true;
}

}  // namespace dss::tools
