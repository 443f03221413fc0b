#include "hil/fault_montecarlo.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "catalog/catalog.hpp"
#include "core/frames.hpp"
#include "core/geodesy.hpp"
#include "core/inclinometer_model.hpp"
#include "fix/fix_pipeline.hpp"
#include "hil/real_sky.hpp"

namespace dss::hil {

namespace {

// Turns v by angle about a random axis normal to it; returns the turn's elevation component
// (the part along the local vertical through the star), in radians.
double turn(Vec3& v, double angle, const Vec3& up, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, kTwoPi);
  const Vec3 a = v.unitOrthogonal(), b = v.cross(a);
  const double phi = u(rng);
  const Vec3 dir = std::cos(phi) * b - std::sin(phi) * a;  // the direction v moves in
  const Vec3 axis = v.cross(dir);
  v = (Eigen::AngleAxisd(angle, axis) * v).normalized();
  const Vec3 elev = up - up.dot(v) * v;
  return elev.norm() > 0 ? angle * dir.dot(elev.normalized()) : 0.0;
}

double elevation(const Vec3& v, const Vec3& up) { return std::asin(std::clamp(v.dot(up), -1.0, 1.0)); }

StarFault draw_fault(const FaultMonteCarloOptions& o, long& next, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  bool per_class = false;
  for (int i = 1; i < kStarFaultCount; ++i) per_class = per_class || o.class_rate[static_cast<std::size_t>(i)] > 0.0;
  if (!per_class) {
    if (u01(rng) >= o.fault_rate) return StarFault::kClean;
    return static_cast<StarFault>(1 + (next++ % (kStarFaultCount - 1)));
  }
  for (int i = 1; i < kStarFaultCount; ++i)
    if (u01(rng) < o.class_rate[static_cast<std::size_t>(i)]) return static_cast<StarFault>(i);
  return StarFault::kClean;
}

// Applies fault f to star `bad` (or the whole list); returns its elevation component (rad).
double apply_fault(StarFault f, std::vector<SeenStar>& stars, std::size_t bad, const Vec3& up_s,
                   const RealSkyConfig& sky, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::uniform_real_distribution<double> misid(0.1 * kRadPerDeg, 3.0 * kRadPerDeg),
      catoff(30.0 * kRadPerArcsec, 300.0 * kRadPerArcsec);
  switch (f) {
    case StarFault::kMisidentified: return turn(stars[bad].v_s, misid(rng), up_s, rng);
    case StarFault::kCatalogOff: return turn(stars[bad].v_s, catoff(rng), up_s, rng);
    case StarFault::kSwapped: std::swap(stars[0].id, stars[bad].id); return 0.0;
    case StarFault::kStuck:
      for (auto& s : stars) s.v_s = stars[0].v_s;
      return 0.0;
    case StarFault::kHotPixel: {
      const Vec3 p(std::tan(sky.half_fov_x_rad) * (2 * u01(rng) - 1),
                   std::tan(sky.half_fov_y_rad) * (2 * u01(rng) - 1), 1.0);
      const Vec3 before = stars[bad].v_s;
      stars[bad].v_s = p.normalized();
      return elevation(stars[bad].v_s, up_s) - elevation(before, up_s);
    }
    default: return 0.0;
  }
}

void count(const FaultFrame& fr, const fix::Fix& f, bool alarm, FaultTally& t, std::vector<double>& pl_over_sigma) {
  ++t.frames;
  if (alarm) ++t.alarms;
  if (fr.valid) {
    ++t.valid;
    if (fr.pl_m >= 0.0 && fr.err_m > fr.pl_m) ++t.over_pl;
    if (fr.err_m > 5.0 * fr.sigma_geo_m) ++t.over_5_sigma;
    if (fr.pl_m >= 0.0 && fr.fault == StarFault::kClean) pl_over_sigma.push_back(fr.pl_m / f.cov.sigma_geo_m);
  }
  const bool single = fr.fault == StarFault::kMisidentified || fr.fault == StarFault::kCatalogOff ||
                      fr.fault == StarFault::kHotPixel;
  if (single && std::fabs(fr.elev_arcsec) >= 60.0) {
    ++t.detectable;
    if (fr.valid && !fr.fault_excluded) ++t.detectable_missed;
    if (fr.valid && fr.fault_excluded) ++t.detectable_excluded;
  }
}

}  // namespace

const char* to_string(StarFault f) {
  static const char* const kNames[] = {"clean", "misidentified", "catalog_off", "swapped", "stuck", "hot_pixel"};
  return kNames[static_cast<int>(f)];
}

FaultMonteCarloResult run_fault_montecarlo(const FaultMonteCarloOptions& o,
                                           const std::function<void(const FaultFrame&)>& each,
                                           const std::function<void(long, long)>& progress) {
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  RealSkyConfig sky;
  fix::PipelineConfig pc;
  pc.integrity = o.integrity;
  fix::FixPipeline pipeline;
  pipeline.configure(pc);
  FaultMonteCarloResult result;
  std::vector<double> pl_over_sigma;
  long next_fault = 0;
  const std::int64_t t0 = 1622520720000000LL;  // 2021-06-01, then up to a year on
  for (long k = 0; k < o.frames; ++k) {
    if (progress && (k & 1023) == 0) progress(k, o.frames);
    const double lat = std::asin(2.0 * u01(rng) - 1.0) * 0.9, lon = kPi * (2.0 * u01(rng) - 1.0);
    const TiltAngles tilt{o.tilt_max_rad * (2.0 * u01(rng) - 1.0), o.tilt_max_rad * (2.0 * u01(rng) - 1.0)};
    const double heading = kTwoPi * u01(rng);
    const std::int64_t t_us = t0 + static_cast<std::int64_t>(u01(rng) * 3.15e13);
    const Mat3 c_an = c_al_from_tilt(tilt) * c_ln_nominal();
    const Mat3 c_fa = c_fn_from_angles(lon, lat, heading) * c_an.transpose();
    std::vector<SeenStar> stars = observe_real_sky(sky, t_us, lat, lon, 0.0, c_fa, rng);
    if (static_cast<int>(stars.size()) < o.min_stars) continue;
    const Vec3 g_a = c_fa.transpose() * gravity_f_from_lat_lon(lat, lon);
    InclinometerReading r;
    angles_from_gravity_a(g_a, r.x_rad, r.y_rad);
    r.x_rad += pc.noise.sigma_incl_rad * n01(rng);
    r.y_rad += pc.noise.sigma_incl_rad * n01(rng);
    FaultFrame fr;
    fr.fault = draw_fault(o, next_fault, rng);
    const std::size_t bad = stars.size() / 2;
    fr.elev_arcsec = apply_fault(fr.fault, stars, bad, -g_a, sky, rng) * kArcsecPerRad;
    fr.n_stars = static_cast<int>(stars.size());
    pipeline.reset_pool();
    pipeline.begin_frame(astro::UtcTime{t_us, false}, r);
    for (const SeenStar& s : stars) {
      catalog::CatalogEntry e;
      if (!catalog::find_by_id(s.id, e)) continue;
      pipeline.add_star(s.v_s, astro::StarPlace{e.ra_rad, e.dec_rad, e.pmra_rad_per_yr, e.pmdec_rad_per_yr, e.parallax_rad}, s.id);
    }
    const fix::FrameOutcome out = pipeline.end_frame(1);
    const fix::Fix f = pipeline.solve_pool();
    fr.valid = f.valid;
    fr.integrity = f.integrity;
    fr.n_excluded = f.n_excluded;
    fr.fault_excluded = out.accepted && !(out.used >> bad & 1u);
    if (f.valid) {
      fr.err_m = great_circle_rad(f.lat_rad, f.lon_rad, lat, lon) * mean_radius_m(kWgs84, lat);
      fr.sigma_geo_m = f.cov.sigma_geo_m;
      if (f.pl_available) fr.pl_m = f.protection_level_m;
    }
    count(fr, f, !out.accepted || out.n_excluded > 0, result.tally[static_cast<std::size_t>(fr.fault)], pl_over_sigma);
    if (each) each(fr);
  }
  if (progress) progress(o.frames, o.frames);
  if (!pl_over_sigma.empty()) {
    const auto mid = pl_over_sigma.begin() + static_cast<long>(pl_over_sigma.size() / 2);
    std::nth_element(pl_over_sigma.begin(), mid, pl_over_sigma.end());
    result.median_pl_over_sigma = *mid;
  }
  return result;
}

}  // namespace dss::hil
