#pragma once
// A stationary sextant at a site for the firmware tests: attitude from heading and tilt (docs/conventions.md
// frames), the real sky through hil::observe_real_sky, the inclinometer's angles from the true
// gravity (eq. 8 inverse), and the frame the ST-16RT driver would deliver.
#include <random>

#include "core/frames.hpp"
#include "core/inclinometer_model.hpp"
#include "firmware/fix_engine.hpp"
#include "hil/real_sky.hpp"
#include "st16rt/st16rt_result.hpp"

namespace dss::test {

struct TestScene {
  double lat_rad = 43.6577 * kRadPerDeg;
  double lon_rad = -79.3788 * kRadPerDeg;
  double heading_rad = 0.5;
  TiltAngles tilt{0.03, -0.02};
  std::int64_t t0_utc_us = 1622520720000000LL;  // 2021-06-01T04:12:00Z
  double sigma_incl_rad = 3.6 * kRadPerArcsec;
  hil::RealSkyConfig sky{};

  Mat3 c_fa() const {
    const Mat3 c_an = c_al_from_tilt(tilt) * c_ln_nominal();
    return c_fn_from_angles(lon_rad, lat_rad, heading_rad) * c_an.transpose();
  }
  // C_SA = I: the tracker looks along F_A's +z (up).
  Mat3 c_fs() const { return c_fa(); }

  st16rt::TrackerResult tracker(std::int64_t t_utc_us, std::mt19937_64& rng) const {
    st16rt::TrackerResult r;
    r.t_exposure_us = t_utc_us;
    const auto stars = hil::observe_real_sky(sky, t_utc_us, lat_rad, lon_rad, 0.0, c_fs(), rng);
    r.n_stars = stars.size();
    for (std::size_t i = 0; i < stars.size(); ++i) {
      r.stars[i].id = stars[i].id;
      r.stars[i].v_s = {stars[i].v_s.x(), stars[i].v_s.y(), stars[i].v_s.z()};
      r.stars[i].mag = stars[i].mag;
    }
    return r;
  }

  firmware::InclinometerSample inclinometer(std::mt19937_64& rng) const {
    const Vec3 g_a = c_fa().transpose() * gravity_f_from_lat_lon(lat_rad, lon_rad);
    std::normal_distribution<double> n01(0.0, 1.0);
    firmware::InclinometerSample s;
    angles_from_gravity_a(g_a, s.x_rad, s.y_rad);
    s.x_rad += sigma_incl_rad * n01(rng);
    s.y_rad += sigma_incl_rad * n01(rng);
    s.temp_c = 20.0;
    return s;
  }
};

}  // namespace dss::test
