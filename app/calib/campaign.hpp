#pragma once
// The calibration's input: every frame of every orientation at one known site. Each frame holds
// what the residual model needs and nothing it can compute itself: the measured stars, their
// catalog directions in F_F at the *stamped* time (apparent place, as the tracker should see
// them), the CIP axis in F_F (the timing model turns about it, eq. 54), and the inclinometer's
// raw reading (angles and temperature, before any calibration).
#include <cstdint>
#include <vector>

#include "core/covariance.hpp"
#include "core/geodesy.hpp"
#include "core/inclinometer_model.hpp"
#include "core/types.hpp"

namespace dss::calib {

// Sidereal day of eq. 54 (docs/conventions.md) and the Earth's rotation rate about the CIP (the
// default of a campaign built by hand; a log's campaign takes its body's rate).
inline constexpr double kSiderealDayS = 86164.0905;
inline constexpr double kEarthRateRadPerS = kTwoPi / kSiderealDayS;

struct CalStar {
  Vec3 s_s = Vec3::UnitZ();  // measured direction in F_S (unit)
  Vec3 s_f = Vec3::UnitZ();  // catalog direction in F_F at the stamped time (unit)
  std::int64_t id = 0;       // catalog id, for reports
};

struct CalFrame {
  std::vector<CalStar> stars;
  Vec3 cip_f = Vec3::UnitZ();    // CIP axis in F_F at the stamp (unit)
  InclinometerReading incl;      // raw theta~_x, theta~_y (rad) and temperature (degC)
  std::int32_t orientation = 0;  // frames with equal ids were taken at one orientation
  double t_s = 0.0;              // stamped time, s since any epoch (reports only)
};

struct CalSite {
  double lat_rad = 0.0;  // geodetic latitude of the known site
  double lon_rad = 0.0;  // east longitude
  double h_m = 0.0;
};

struct CalSetup {
  Mat3 c_sa = Mat3::Identity();  // F_A -> F_S
  NoiseModel noise;              // per-axis star and inclinometer noise (1 sigma)
  Ellipsoid ellipsoid = kWgs84;
  // The body's rotation about its pole (rad/s): the timing model turns the sky by it over dt.
  double rotation_rate_rad_per_s = kEarthRateRadPerS;
};

struct Campaign {
  CalSite site;
  CalSetup setup;
  std::vector<CalFrame> frames;
};

}  // namespace dss::calib
