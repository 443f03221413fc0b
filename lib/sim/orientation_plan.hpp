#pragma once
// Orientation plans for simulated observation logs: the sequence of (heading, tilt) the
// sextant is put through. Plans (paper §4.4-4.5 and §5):
//   random      heading uniform, inclinometer tilts beta, gamma ~ N(0, sigma) each;
//   headings    a fixed list of headings at one tilt (level by default);
//   strapdown   §4.4: at each of four headings 90 deg apart, level and then tilted by 10 deg
//               about four axes 90 deg apart (20 orientations);
//   articulate  §4.5: held level (within 0.02 deg) at six headings 60 deg apart;
//   spin        in situ, without truth (docs/calibration.md): the rover turns in place through
//               spin_headings headings on each of a few slopes (spin_tilts_rad, the first
//               usually level); on a slope the tilt's direction in the unit turns with the
//               heading, so every heading tilts the two sub-sensors differently.
// `jitter` perturbs every heading and tilt axis uniformly by up to that much ("approximately").
#include <cstdint>
#include <string_view>
#include <vector>

#include "core/inclinometer_model.hpp"
#include "core/types.hpp"

namespace dss::sim {

enum class PlanKind : std::uint8_t { kRandom, kHeadings, kStrapdown, kArticulate, kSpin };

// "random", "headings", "strapdown", "articulate", "spin"; false for anything else.
bool parse_plan_kind(std::string_view name, PlanKind& out);

struct PlanOptions {
  PlanKind kind = PlanKind::kRandom;
  int orientations = 10;                       // random: how many
  double tilt_sigma_rad = 2.0 * kRadPerDeg;     // random: per axis
  std::vector<double> headings_rad{0.0, 0.5 * kPi, kPi, 1.5 * kPi};  // headings plan
  double tilt_rad = 0.0;                       // headings plan: tilt about the unit's y axis
  double strapdown_tilt_rad = 10.0 * kRadPerDeg;
  double articulate_max_tilt_rad = 0.02 * kRadPerDeg;
  int articulate_headings = 6;
  std::vector<double> spin_tilts_rad{0.0, 5.0 * kRadPerDeg, 10.0 * kRadPerDeg};  // slopes
  int spin_headings = 6;                                                          // per slope
  double jitter_rad = 0.0;
  std::uint64_t seed = 1;
};

struct PlannedOrientation {
  double heading_rad = 0.0;  // azimuth of the inclinometer x axis
  TiltAngles tilt;           // C_AL = R1(gamma) R2(beta)
};

std::vector<PlannedOrientation> make_plan(const PlanOptions& options);

}  // namespace dss::sim
