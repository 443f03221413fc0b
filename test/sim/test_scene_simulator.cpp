// The forward model of `dss simulate`: the inclinometer inverse, the orientation plans, and a
// round trip of simulated frames back through the core solver (the firmware's chain: astronomy
// at stamped + dt, calibration chain for g_A, refraction removed, solve, + dphi) to the site.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "astro/apparent_place.hpp"
#include "astro/refraction.hpp"
#include "core/covariance.hpp"
#include "core/elevation_solver.hpp"
#include "core/frames.hpp"
#include "core/geodesy.hpp"
#include "core/inclinometer_model.hpp"
#include "sim/catalog_sky.hpp"
#include "sim/inclinometer_inverse.hpp"
#include "sim/orientation_plan.hpp"
#include "sim/scene_simulator.hpp"

using namespace dss;
using namespace dss::sim;

namespace {

const StarListSky& sky() {
  static const StarListSky s = make_catalog_sky(9.0);
  return s;
}

// 2021-06-01T04:12:00Z in POSIX microseconds.
constexpr std::int64_t kStartUs = 1622520720LL * 1000000LL;

SextantCalibration typical_errors() {
  SextantCalibration cal;
  cal.incl.r_x_rad = Vec3(0.002, -0.004, 0.003);
  cal.incl.r_y_rad = Vec3(-0.003, 0.001, 0.005);
  cal.incl.scale[0] = 1.004;
  cal.incl.scale[1] = 0.997;
  cal.incl.k_scale_per_c[0] = 2e-4;
  cal.incl.k_scale_per_c[1] = -1e-4;
  cal.incl.k_zero_rad_per_c[0] = 3e-6;
  cal.incl.k_zero_rad_per_c[1] = -2e-6;
  cal.incl.t_cal_c = 20.0;
  cal.dt_s = 0.75;
  cal.dphi_rad = 12.0 * kRadPerArcsec;
  return cal;
}

struct Fix {
  Vec2 error_m;  // north, east from the truth
  double sigma_geo_m = 0.0;
  int n_stars = 0;
};

// What the firmware does with one frame, given its calibration and atmosphere.
Fix solve_frame(const SimulatedFrame& f, const SceneConfig& truth, const SextantCalibration& cal,
                const astro::Atmosphere& atm) {
  astro::UtcTime t;
  EXPECT_EQ(astro::utc_plus_seconds(f.t_stamp, cal.dt_s, t), Status::kOk);
  astro::ApparentPlace ap;
  EXPECT_EQ(ap.prepare(t, truth.eop, truth.lat_rad, truth.lon_rad, truth.h_m,
                       astro::ApparentPlaceOptions{}),
            Status::kOk);
  Vec3 g_a;
  EXPECT_EQ(gravity_a_from_reading(f.incl, cal.incl, g_a), Status::kOk);
  const Vec3 g_s = truth.c_sa * g_a;
  StarBatch batch;
  batch.reset(static_cast<int>(f.stars.size()), 1);
  for (std::size_t i = 0; i < f.stars.size(); ++i) {
    const SimulatedStar& s = f.stars[i];
    const astro::StarPlace place = astro::star_place_from_catalog_units(
        s.ra_deg, s.dec_deg, s.pmra_mas_per_yr, s.pmdec_mas_per_yr, s.plx_mas);
    const Vec3 v = astro::remove_refraction(s.v_s, -g_s, atm);
    batch.set_star(static_cast<int>(i), ap.star_f(place), v, 0);
  }
  batch.set_gravity(0, g_s);
  GravitySolution sol;
  EXPECT_EQ(solve_gravity(batch, SolveOptions{}, sol), Status::kOk);
  FixCovariance cov;
  EXPECT_EQ(fix_covariance(batch, sol, NoiseModel{truth.sigma_star_rad, truth.sigma_incl_rad},
                           kWgs84, cov),
            Status::kOk);
  const GeoAngles ll = lat_lon_from_gravity_f(sol.g_f);
  Fix fix;
  fix.error_m = north_east_offset_m(kWgs84, truth.lat_rad, truth.lon_rad,
                                    ll.lat_rad + cal.dphi_rad, ll.lon_rad);
  fix.sigma_geo_m = cov.sigma_geo_m;
  fix.n_stars = batch.n_stars;
  return fix;
}

std::vector<SimulatedFrame> simulate(const SceneConfig& config, const PlanOptions& plan_options,
                                     int frames_per_orientation) {
  const SceneSimulator sim(config, sky());
  Xoshiro256pp rng(7);
  std::vector<SimulatedFrame> frames;
  const auto plan = make_plan(plan_options);
  int k = 0;
  for (std::size_t o = 0; o < plan.size(); ++o) {
    for (int j = 0; j < frames_per_orientation; ++j, ++k) {
      astro::UtcTime t{kStartUs + 500000LL * k, false};
      SimulatedFrame f;
      EXPECT_EQ(sim.frame(t, 0.5 * k, plan[o], static_cast<int>(o), rng, f), Status::kOk);
      frames.push_back(f);
    }
  }
  return frames;
}

}  // namespace

TEST(InclinometerInverse, CorrectionChainGivesBackTheTrueGravity) {
  Xoshiro256pp rng(3);
  const NormalZiggurat& n01 = standard_normal();
  for (int trial = 0; trial < 500; ++trial) {
    InclinometerCalibration cal;
    cal.r_x_rad = Vec3(n01(rng), n01(rng), n01(rng)) * 0.01;
    cal.r_y_rad = Vec3(n01(rng), n01(rng), n01(rng)) * 0.01;
    for (int k = 0; k < 2; ++k) {
      cal.scale[k] = 1.0 + 0.01 * n01(rng);
      cal.k_scale_per_c[k] = 5e-4 * n01(rng);
      cal.k_zero_rad_per_c[k] = 2e-5 * n01(rng);
    }
    const double temp = -20.0 + 70.0 * rng.uniform();
    // Tilts up to ~40 deg from level.
    const Vec3 g = Vec3(0.5 * n01(rng) * 0.6, 0.5 * n01(rng) * 0.6, -1.0).normalized();
    InclinometerReading raw;
    ASSERT_EQ(raw_reading_for_gravity(g, temp, cal, raw), Status::kOk) << trial;
    EXPECT_EQ(raw.temp_c, temp);
    Vec3 back;
    ASSERT_EQ(gravity_a_from_reading(raw, cal, back), Status::kOk);
    EXPECT_LT((back - g).norm(), 1e-12) << trial;
  }
  InclinometerReading untouched;
  untouched.x_rad = 7.0;
  EXPECT_EQ(raw_reading_for_gravity(Vec3(0, 0, 2), 20.0, InclinometerCalibration{}, untouched),
            Status::kInvalidInput);
  EXPECT_EQ(untouched.x_rad, 7.0);
  // With no calibration error the raw angles are the plain inverse of eq. 8.
  InclinometerReading plain;
  const Vec3 g = Vec3(0.1, -0.2, -1.0).normalized();
  ASSERT_EQ(raw_reading_for_gravity(g, 25.0, InclinometerCalibration{}, plain), Status::kOk);
  double tx, ty;
  angles_from_gravity_a(g, tx, ty);
  EXPECT_NEAR(plain.x_rad, tx, 1e-14);
  EXPECT_NEAR(plain.y_rad, ty, 1e-14);
}

TEST(OrientationPlan, PlansFollowThePaper) {
  PlanOptions o;
  o.kind = PlanKind::kStrapdown;
  const auto strap = make_plan(o);
  ASSERT_EQ(strap.size(), 20u);  // 4 headings x (level + 4 tilts)
  int tilted = 0;
  for (const auto& p : strap) {
    const double t = std::hypot(p.tilt.beta_rad, p.tilt.gamma_rad);
    if (t > 0.0) {
      EXPECT_NEAR(t, 10.0 * kRadPerDeg, 1e-12);
      ++tilted;
    }
  }
  EXPECT_EQ(tilted, 16);
  EXPECT_NEAR(strap[5].heading_rad, 0.5 * kPi, 1e-12);
  o.kind = PlanKind::kArticulate;
  const auto art = make_plan(o);
  ASSERT_EQ(art.size(), 6u);
  for (std::size_t k = 0; k < art.size(); ++k) {
    EXPECT_NEAR(art[k].heading_rad, kTwoPi * static_cast<double>(k) / 6.0, 1e-12);
    EXPECT_LE(std::hypot(art[k].tilt.beta_rad, art[k].tilt.gamma_rad), 0.02 * kRadPerDeg);
  }
  o.kind = PlanKind::kRandom;
  o.orientations = 7;
  EXPECT_EQ(make_plan(o).size(), 7u);
  o.kind = PlanKind::kHeadings;
  o.headings_rad = {0.1, 0.2, 0.3};
  const auto h = make_plan(o);
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[2].heading_rad, 0.3);
  PlanKind k0;
  // Spin in place on each slope: the tilt keeps the slope's size and turns with the heading.
  o.kind = PlanKind::kSpin;
  o.spin_tilts_rad = {0.0, 0.1};
  o.spin_headings = 4;
  const auto spin = make_plan(o);
  ASSERT_EQ(spin.size(), 8u);
  for (int j = 0; j < 8; ++j) {
    const auto u = static_cast<std::size_t>(j);
    EXPECT_NEAR(std::hypot(spin[u].tilt.beta_rad, spin[u].tilt.gamma_rad), j < 4 ? 0.0 : 0.1, 1e-12);
    EXPECT_NEAR(spin[u].heading_rad, 0.5 * kPi * (j % 4), 1e-12);
  }
  // A quarter turn turns the tilt's direction in the unit by a quarter turn the other way.
  EXPECT_NEAR(spin[5].tilt.beta_rad, spin[4].tilt.gamma_rad, 1e-12);
  EXPECT_TRUE(parse_plan_kind("spin", k0));
  PlanKind k;
  EXPECT_TRUE(parse_plan_kind("strapdown", k));
  EXPECT_EQ(k, PlanKind::kStrapdown);
  EXPECT_FALSE(parse_plan_kind("sideways", k));
}

// Noise-free frames with calibration errors, refraction and temperature drift: the correct
// calibration brings every fix back onto the site; the default one does not.
TEST(SceneSimulator, RoundTripThroughTheSolverRecoversTheSite) {
  SceneConfig config;
  config.lat_rad = -33.9 * kRadPerDeg;
  config.lon_rad = 151.2 * kRadPerDeg;
  config.h_m = 40.0;
  config.calibration = typical_errors();
  config.atmosphere.pressure_hpa = 1010.0;
  config.atmosphere.temp_c = 15.0;
  config.temp_start_c = 12.0;
  config.temp_drift_c_per_s = 0.5;  // the inclinometer warms by 10 degC over the run
  config.c_sa = (Eigen::AngleAxisd(0.01, Vec3::UnitX()) * Eigen::AngleAxisd(-0.02, Vec3::UnitY()))
                    .toRotationMatrix();
  PlanOptions plan;
  plan.kind = PlanKind::kStrapdown;
  const auto frames = simulate(config, plan, 1);
  ASSERT_EQ(frames.size(), 20u);
  double worst_m = 0.0, worst_uncal_m = 1e9;
  for (const SimulatedFrame& f : frames) {
    EXPECT_EQ(f.stars.size(), 10u);
    const Fix fix = solve_frame(f, config, config.calibration, config.atmosphere);
    worst_m = std::max(worst_m, fix.error_m.norm());
    const Fix uncal = solve_frame(f, config, SextantCalibration{}, config.atmosphere);
    worst_uncal_m = std::min(worst_uncal_m, uncal.error_m.norm());
  }
  EXPECT_LT(worst_m, 0.3);
  EXPECT_GT(worst_uncal_m, 100.0);
  // The refraction was really added: removing none leaves an error.
  const Fix airless = solve_frame(frames[3], config, config.calibration, astro::Atmosphere{});
  EXPECT_GT(airless.error_m.norm(), 1.0);
}

// With the sensors' noise the fixes scatter as the covariance model predicts.
TEST(SceneSimulator, NoisyFramesScatterAsPredicted) {
  SceneConfig config;
  config.sigma_star_rad = 7.2 * kRadPerArcsec;
  config.sigma_incl_rad = 3.6 * kRadPerArcsec;
  PlanOptions plan;
  plan.kind = PlanKind::kArticulate;
  const auto frames = simulate(config, plan, 100);
  double chi2 = 0.0;
  for (const SimulatedFrame& f : frames) {
    const Fix fix = solve_frame(f, config, config.calibration, config.atmosphere);
    chi2 += fix.error_m.squaredNorm() / (fix.sigma_geo_m * fix.sigma_geo_m);
  }
  EXPECT_NEAR(chi2 / static_cast<double>(frames.size()), 1.0, 0.15);
}

TEST(SceneSimulator, AttitudeAndTimesAreTheTruth) {
  SceneConfig config;
  config.calibration.dt_s = 2.0;
  const SceneSimulator sim(config, sky());
  Xoshiro256pp rng(1);
  SimulatedFrame f;
  const astro::UtcTime t{kStartUs, false};
  ASSERT_EQ(sim.frame(t, 0.0, PlannedOrientation{0.3, {0.01, -0.02}}, 4, rng, f), Status::kOk);
  EXPECT_EQ(f.t_stamp.t_utc_us, kStartUs);
  EXPECT_EQ(f.orientation, 4);
  // q_si maps each star's apparent F_I direction (at the true time) onto its F_S vector.
  astro::UtcTime t_true;
  ASSERT_EQ(astro::utc_plus_seconds(t, 2.0, t_true), Status::kOk);
  astro::ApparentPlace ap;
  ASSERT_EQ(ap.prepare(t_true, config.eop, config.lat_rad, config.lon_rad, config.h_m,
                       astro::ApparentPlaceOptions{}),
            Status::kOk);
  for (const SimulatedStar& s : f.stars) {
    const Vec3 s_i = ap.star_i(astro::star_place_from_catalog_units(
        s.ra_deg, s.dec_deg, s.pmra_mas_per_yr, s.pmdec_mas_per_yr, s.plx_mas));
    EXPECT_LT((f.q_si.toRotationMatrix() * s_i - s.v_s).norm(), 1e-9);
    EXPECT_TRUE(config.camera.in_field(s.v_s));
  }
  // Stars are the brightest in the field, brightest first.
  for (std::size_t i = 1; i < f.stars.size(); ++i) EXPECT_LE(f.stars[i - 1].mag, f.stars[i].mag);
}
