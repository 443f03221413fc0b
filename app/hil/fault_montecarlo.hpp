#pragma once
// The integrity test's rates over Monte Carlo frames of the real sky (the linked catalog, the
// brightest stars a tracker sees) through the fix pipeline the firmware and `dss solve` run, with
// the faults star trackers have (docs/integrity.md): a misidentified star (its measured vector
// turned 0.1-3 deg), a catalog place 30"-5' off, two swapped ids, a stuck list (every vector the
// same), a hot pixel (a false star anywhere in the field). `dss montecarlo --figure integrity`
// prints them so that a user can size p_false_alarm and max_excluded for a tracker. Host only.
#include <array>
#include <cstdint>
#include <functional>
#include <string>

#include "fix/integrity.hpp"

namespace dss::hil {

enum class StarFault : std::uint8_t { kClean = 0, kMisidentified, kCatalogOff, kSwapped, kStuck, kHotPixel };
inline constexpr int kStarFaultCount = 6;
const char* to_string(StarFault f);

struct FaultMonteCarloOptions {
  long frames = 100000;
  std::uint64_t seed = 7;
  // Per frame: with probability fault_rate one fault, the classes taken in turn ...
  double fault_rate = 0.5;
  // ... unless any of these is set: then each class at its own probability per frame (the first
  // drawn wins; the rest of the frames are clean).
  std::array<double, kStarFaultCount> class_rate{};  // index StarFault; [0] unused
  fix::IntegrityConfig integrity{1e-3, 1e-3, 1e-3, 2};
  double tilt_max_rad = 0.087;  // each axis uniform in +-this
  int min_stars = 6;            // frames with fewer stars in view are skipped
};

struct FaultTally {
  long frames = 0;
  long alarms = 0;        // the test failed before any exclusion (refused, or stars excluded)
  long valid = 0;
  long over_pl = 0;       // valid fixes whose error exceeds their protection level
  long over_5_sigma = 0;  // valid fixes whose error exceeds 5 sigma_geo
  long detectable = 0;    // a single fault with >= 60" of elevation component
  long detectable_excluded = 0, detectable_missed = 0;  // ... valid with it excluded / kept
};

// One frame's outcome, for the per-frame table (the error / PL figure).
struct FaultFrame {
  StarFault fault = StarFault::kClean;
  double elev_arcsec = 0.0;  // the fault's elevation component
  int n_stars = 0;
  bool valid = false;
  fix::Integrity integrity = fix::Integrity::kNotSolved;
  int n_excluded = 0;
  bool fault_excluded = false;
  double err_m = 0.0, sigma_geo_m = 0.0, pl_m = -1.0;  // pl_m < 0: unavailable
};

struct FaultMonteCarloResult {
  std::array<FaultTally, kStarFaultCount> tally{};
  double median_pl_over_sigma = 0.0;  // clean frames
};

// Runs the frames (one thread, deterministic in options.seed); `each` sees every frame and
// `progress(done, total)` is called every 1024 frames.
FaultMonteCarloResult run_fault_montecarlo(const FaultMonteCarloOptions& options,
                                           const std::function<void(const FaultFrame&)>& each,
                                           const std::function<void(long, long)>& progress);

}  // namespace dss::hil
