#include "emulators/scene.hpp"

#include <algorithm>
#include <cmath>

#include "core/frames.hpp"
#include "core/star_batch.hpp"
#include "sim/synthetic_frame.hpp"

namespace dss::emu {

namespace {
sim::SyntheticScene to_sim(const SceneConfig& c) {
  sim::SyntheticScene s;
  s.lat_rad = c.lat_deg * kRadPerDeg;
  s.lon_rad = c.lon_deg * kRadPerDeg;
  s.heading_rad = c.heading_deg * kRadPerDeg;
  s.beta_rad = c.beta_deg * kRadPerDeg;
  s.gamma_rad = c.gamma_deg * kRadPerDeg;
  s.c_sa = c.c_sa;
  s.sigma_star_rad = c.sigma_star_arcsec * kRadPerArcsec;
  s.sigma_incl_rad = 0.0;  // the tilt path adds its own noise after the calibration errors
  return s;
}

// Earth Rotation Angle (IAU 2000), UT1 taken as UTC: enough for an emulated attitude, which the
// sextant uses for heading only.
double earth_rotation_angle(std::int64_t t_utc_us) {
  const double days = (static_cast<double>(t_utc_us) * 1e-6) / 86400.0 + 2440587.5 - 2451545.0;
  const double f = std::fmod(days, 1.0);
  return kTwoPi * std::fmod(f + 0.7790572732640 + 0.00273781191135448 * days, 1.0);
}
}  // namespace

std::size_t SyntheticSky::observe(std::int64_t, const Mat3&, std::span<StarSighting> out,
                                  std::mt19937_64& rng) {
  const int n = static_cast<int>(std::min<std::size_t>(out.size(), static_cast<std::size_t>(
                                                                   std::clamp(cfg_.n_stars, 0, kMaxStars))));
  if (n == 0) return 0;
  StarBatch batch;
  sim::make_synthetic_batch(to_sim(cfg_), n, rng, batch);
  std::uniform_int_distribution<std::uint32_t> id(1, 118'000);
  std::uniform_real_distribution<double> mag(1.0, 9.0);
  for (int i = 0; i < n; ++i) {
    StarSighting& s = out[static_cast<std::size_t>(i)];
    s.id = id(rng);
    s.v_s = batch.star_s.row(i).transpose();
    s.mag = mag(rng);
  }
  return static_cast<std::size_t>(n);
}

bool raw_angles_for_gravity(const Vec3& g_a, const InclinometerCalibration& cal, double temp_c,
                            double& x_rad, double& y_rad) {
  double tx = 0, ty = 0;
  angles_from_gravity_a(g_a, tx, ty);
  double rx = tx, ry = ty;
  for (int it = 0; it < 50; ++it) {
    Vec3 g;
    if (gravity_a_from_reading({rx, ry, temp_c}, cal, g) != Status::kOk) return false;
    double gx = 0, gy = 0;
    angles_from_gravity_a(g, gx, gy);
    const double ex = gx - tx, ey = gy - ty;
    if (std::fabs(ex) < 1e-13 && std::fabs(ey) < 1e-13) {
      x_rad = rx;
      y_rad = ry;
      return true;
    }
    const double dt = temp_c - cal.t_cal_c;
    rx -= ex / (cal.scale[0] * (1.0 + cal.k_scale_per_c[0] * dt));
    ry -= ey / (cal.scale[1] * (1.0 + cal.k_scale_per_c[1] * dt));
  }
  return false;
}

SceneModel::SceneModel(const SceneConfig& cfg, std::unique_ptr<SkySource> sky)
    : cfg_(cfg), sky_(sky ? std::move(sky) : std::make_unique<SyntheticSky>(cfg)), rng_(cfg.seed) {
  const sim::SyntheticScene s = to_sim(cfg);
  c_fs_ = sim::scene_c_fs(s);
  const Vec3 g_f = gravity_f_from_lat_lon(s.lat_rad, s.lon_rad);
  g_a_ = (c_fs_ * cfg.c_sa).transpose() * g_f;
}

st16rt::TrackerResult SceneModel::tracker_result(std::int64_t t_utc_us) {
  st16rt::TrackerResult r;
  r.frame_counter = ++frame_counter_;
  r.t_exposure_us = t_utc_us;
  r.exposure_us = 100'000;
  // C_SI = C_SF C_FI with C_FI = R3(ERA) (precession, nutation, polar motion left out).
  const double era = earth_rotation_angle(t_utc_us);
  Mat3 c_fi;
  c_fi << std::cos(era), std::sin(era), 0, -std::sin(era), std::cos(era), 0, 0, 0, 1;
  const Mat3 c_si = c_fs_.transpose() * c_fi;
  const Quat q(c_si);
  r.q_si = {q.w(), q.x(), q.y(), q.z()};
  r.attitude_valid = true;
  std::array<StarSighting, st16rt::wire::kMaxResultStars> seen{};
  const std::size_t n = sky_->observe(t_utc_us, c_fs_, seen, rng_);
  r.n_stars = n;
  for (std::size_t i = 0; i < n; ++i)
    r.stars[i] = {seen[i].id, {seen[i].v_s.x(), seen[i].v_s.y(), seen[i].v_s.z()}, seen[i].mag};
  return r;
}

TiltObservation SceneModel::tilt_reading(std::int64_t t_utc_us) {
  const double t_s = static_cast<double>(t_utc_us - cfg_.t0_utc_us) * 1e-6;
  const double temp = cfg_.temp_c + cfg_.temp_drift_c_per_s * t_s;
  double x = 0, y = 0;
  if (!raw_angles_for_gravity(g_a_, cfg_.incl_errors, temp, x, y)) angles_from_gravity_a(g_a_, x, y);
  std::normal_distribution<double> n(0.0, cfg_.sigma_incl_arcsec * kRadPerArcsec);
  return {(x + n(rng_)) * kDegPerRad, (y + n(rng_)) * kDegPerRad, temp};
}

}  // namespace dss::emu
