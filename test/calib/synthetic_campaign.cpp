#include "synthetic_campaign.hpp"

#include <cmath>
#include <vector>

#include "core/frames.hpp"
#include "core/inclinometer_model.hpp"
#include "core/rotations.hpp"
#include "sim/synthetic_frame.hpp"

namespace dss::calib::synth {

CalibrationParams typical_errors() {
  CalibrationParams p;
  const double d = kRadPerDeg;
  p.x = {0.05 * d, -0.03 * d, 0.04 * d, 0.02 * d, -0.05 * d, -0.03 * d, 0.3,
         1.0 * kRadPerArcsec, 1.0 + 1e-3, 1.0 - 8e-4, 3e-4, -2e-4, 0.002 * d, -0.0015 * d};
  p.t_cal_c = 20.0;
  return p;
}

void raw_angles_for(const Vec3& g_a, const CalibrationParams& p, double temp_c, double& tx,
                    double& ty) {
  // n^x = C(r_x) n(theta^x) is normal to g_A: n(theta^x) . (C(r_x)^T g_A) = 0, on the branch of
  // docs/conventions.md (theta_x = atan2(-g_y, -g_z)); likewise for y.
  const Vec3 hx = rotation_from_vector(Vec3(p.x[kRx1], p.x[kRx2], p.x[kRx3])).transpose() * g_a;
  const Vec3 hy = rotation_from_vector(Vec3(p.x[kRy1], p.x[kRy2], p.x[kRy3])).transpose() * g_a;
  const double hat_x = std::atan2(-hx.y(), -hx.z());
  const double hat_y = std::atan2(hy.x(), -hy.z());
  const double dt = temp_c - p.t_cal_c;
  tx = (hat_x - p.x[kKZx] * dt) / (p.x[kSx] * (1.0 + p.x[kKSx] * dt));
  ty = (hat_y - p.x[kKZy] * dt) / (p.x[kSy] * (1.0 + p.x[kKSy] * dt));
}

namespace {

struct Orientation {
  double heading_rad, beta_rad, gamma_rad;
};

std::vector<Orientation> plan_orientations(const CampaignSpec& s, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> jitter(-3.0 * kRadPerDeg, 3.0 * kRadPerDeg);
  std::vector<Orientation> out;
  if (s.plan == Plan::kStrapdown) {
    // Level, then tilted by tilt_deg toward four directions 90 deg apart, at each heading.
    const double t = s.tilt_deg * kRadPerDeg;
    for (int h = 0; h < 4; ++h) {
      const double heading = h * 0.5 * kPi + s.heading_offset_deg * kRadPerDeg + jitter(rng);
      out.push_back({heading, 0.1 * jitter(rng), 0.1 * jitter(rng)});
      for (int d = 0; d < 4; ++d) {
        const double az = (s.tilt_azimuth_deg + 90.0 * d) * kRadPerDeg + 0.1 * jitter(rng);
        const Vec3 g_a(std::sin(t) * std::cos(az), -std::sin(t) * std::sin(az), -std::cos(t));
        const TiltAngles ta = tilt_from_gravity_a(g_a);
        out.push_back({heading, ta.beta_rad, ta.gamma_rad});
      }
    }
  } else {
    std::uniform_real_distribution<double> level(-s.level_within_deg * kRadPerDeg,
                                                 s.level_within_deg * kRadPerDeg);
    for (int h = 0; h < 6; ++h) {
      out.push_back({h * kPi / 3.0 + s.heading_offset_deg * kRadPerDeg + jitter(rng), level(rng),
                     level(rng)});
    }
  }
  return out;
}

}  // namespace

Campaign make_campaign(const CampaignSpec& s, std::mt19937_64& rng) {
  Campaign c;
  c.site.lat_rad = s.lat_deg * kRadPerDeg;
  c.site.lon_rad = s.lon_deg * kRadPerDeg;
  c.setup.noise.sigma_star_rad = s.sigma_star_arcsec * kRadPerArcsec;
  c.setup.noise.sigma_incl_rad = s.sigma_incl_arcsec * kRadPerArcsec;
  const CalibrationParams& p = s.truth;
  const std::vector<Orientation> plan = plan_orientations(s, rng);
  const double duration_s =
      static_cast<double>(plan.size()) * s.orientation_interval_s +
      static_cast<double>(plan.size() * static_cast<std::size_t>(s.frames_per_orientation)) *
          s.frame_interval_s;
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  sim::SyntheticScene scene;
  // The gravity the sextant sees is that of latitude phi - dphi (eq. 55), at the true time.
  scene.lat_rad = c.site.lat_rad - p.x[kDphi];
  scene.lon_rad = c.site.lon_rad;
  scene.c_sa = c.setup.c_sa;
  const double tan_x = std::tan(scene.half_fov_x_rad), tan_y = std::tan(scene.half_fov_y_rad);
  const double sig_s = s.sigma_star_arcsec * kRadPerArcsec;
  const double sig_g = s.sigma_incl_arcsec * kRadPerArcsec;
  const Mat3 back = rotation_from_vector(-s.cip_f * (kEarthRateRadPerS * p.x[kDt]));
  // Outliers: distinct star slots whose measured direction is pushed ~1 deg along the
  // elevation (the direction the residual sees).
  const std::size_t n_slots = plan.size() * static_cast<std::size_t>(s.frames_per_orientation) *
                              static_cast<std::size_t>(s.stars_per_frame);
  std::vector<bool> outlier(n_slots, false);
  for (int o = 0; o < s.outlier_stars && o < static_cast<int>(n_slots); ++o) {
    std::size_t pick = rng() % n_slots;
    while (outlier[pick]) pick = (pick + 1) % n_slots;
    outlier[pick] = true;
  }
  std::size_t slot = 0;
  double t = 0.0;
  for (std::size_t k = 0; k < plan.size(); ++k) {
    scene.heading_rad = plan[k].heading_rad;
    scene.beta_rad = plan[k].beta_rad;
    scene.gamma_rad = plan[k].gamma_rad;
    const Mat3 c_fs = sim::scene_c_fs(scene);
    const Vec3 g_f = gravity_f_from_lat_lon(scene.lat_rad, scene.lon_rad);
    const Vec3 g_a = (c_fs * c.setup.c_sa).transpose() * g_f;
    for (int m = 0; m < s.frames_per_orientation; ++m) {
      CalFrame f;
      f.orientation = static_cast<std::int32_t>(k + 1);
      f.t_s = t;
      f.cip_f = s.cip_f;
      for (int i = 0; i < s.stars_per_frame; ++i) {
        const Vec3 s_s = Vec3((2 * u01(rng) - 1) * tan_x, (2 * u01(rng) - 1) * tan_y, 1.0).normalized();
        // s_F at the stamp: the true-time direction turned back by the timing offset
        // (rotation_from_vector(v) is the active rotation by -v).
        const Vec3 s_f = back * (c_fs * s_s);
        Vec3 meas = sim::perturb_direction(s_s, sig_s, rng);
        if (outlier[slot++]) {
          const Vec3 g_s = c.setup.c_sa * g_a;
          const Vec3 toward = (g_s - g_s.dot(meas) * meas).normalized();
          meas = (meas + (u01(rng) < 0.5 ? 0.02 : -0.02) * toward).normalized();
        }
        f.stars.push_back({meas, s_f, 1000 + i});
      }
      const double temp = s.temp_start_c + s.temp_drift_c * t / duration_s +
                          s.temp_wander_c * std::sin(kTwoPi * t / (0.37 * duration_s));
      // Physical angles of a perfect sensor, plus the unmodelled error and the noise, then the
      // raw reading the injected calibration turns back into them.
      CalibrationParams ideal;
      ideal.x = p.x;
      ideal.x[kSx] = ideal.x[kSy] = 1.0;
      ideal.x[kKSx] = ideal.x[kKSy] = ideal.x[kKZx] = ideal.x[kKZy] = 0.0;
      double hx = 0, hy = 0;
      raw_angles_for(g_a, ideal, temp, hx, hy);
      if (s.nonlinearity) s.nonlinearity(hx, hy);
      hx += sig_g * n01(rng);
      hy += sig_g * n01(rng);
      const double dtc = temp - p.t_cal_c;
      f.incl.x_rad = (hx - p.x[kKZx] * dtc) / (p.x[kSx] * (1.0 + p.x[kKSx] * dtc));
      f.incl.y_rad = (hy - p.x[kKZy] * dtc) / (p.x[kSy] * (1.0 + p.x[kKSy] * dtc));
      f.incl.temp_c = temp;
      c.frames.push_back(std::move(f));
      t += s.frame_interval_s;
    }
    t += s.orientation_interval_s;
  }
  return c;
}

}  // namespace dss::calib::synth
