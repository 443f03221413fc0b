// The Monte Carlo machinery (paper §5): the camera's field, the sky source's selection, the
// tilt models, thread independence, the random numbers and the performance-map algebra.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "astro/body.hpp"
#include "core/frames.hpp"
#include "core/rotations.hpp"
#include "sim/montecarlo.hpp"
#include "sim/performance_map.hpp"
#include "sim/pinhole_camera.hpp"
#include "sim/sky_source.hpp"

using namespace dss;
using namespace dss::sim;

namespace {

const StarListSky& synthetic_sky() {
  static const StarListSky sky = make_synthetic_sky(9.0, 1);
  return sky;
}

}  // namespace

TEST(PinholeCamera, FieldOfTheST16RT) {
  const PinholeCamera cam;
  EXPECT_NEAR(cam.full_fov_x_rad() * kDegPerRad, 20.2, 0.05);
  EXPECT_NEAR(cam.full_fov_y_rad() * kDegPerRad, 15.2, 0.05);
  const Vec3 d = cam.direction_from_pixel({100.25, 1800.5});
  const Vec2 uv = cam.pixel_from_direction(d);
  EXPECT_NEAR(uv.x(), 100.25, 1e-9);
  EXPECT_NEAR(uv.y(), 1800.5, 1e-9);
  EXPECT_TRUE(cam.in_field(cam.direction_from_pixel({0.5, 0.5})));
  EXPECT_TRUE(cam.in_field(Vec3::UnitZ()));
  EXPECT_FALSE(cam.in_field(cam.direction_from_pixel({-1.0, 972.0})));
  EXPECT_FALSE(cam.in_field(cam.direction_from_pixel({1296.0, 1945.0})));
  EXPECT_FALSE(cam.in_field(-Vec3::UnitZ()));
}

TEST(SyntheticSky, CountsAndIsotropy) {
  const StarListSky& sky = synthetic_sky();
  const auto stars = sky.stars();
  EXPECT_NEAR(static_cast<double>(stars.size()), 117000.0, 1.0);
  // Counts per magnitude as on the real sky (Allen): within 2 %.
  for (const auto& [m, n] : std::vector<std::pair<double, double>>{{6.0, 4850}, {8.0, 41000}}) {
    const auto brighter = std::count_if(stars.begin(), stars.end(),
                                        [m](const SkyStar& s) { return s.v_mag <= m; });
    EXPECT_NEAR(static_cast<double>(brighter) / n, 1.0, 0.02) << "V <= " << m;
  }
  Vec3 mean = Vec3::Zero();
  for (const SkyStar& s : stars) {
    EXPECT_NEAR(s.dir_i.norm(), 1.0, 1e-12);
    mean += s.dir_i;
  }
  EXPECT_LT((mean / static_cast<double>(stars.size())).norm(), 0.01);
  EXPECT_TRUE(std::is_sorted(stars.begin(), stars.end(),
                             [](const SkyStar& a, const SkyStar& b) { return a.v_mag < b.v_mag; }));
}

TEST(StarListSky, BrightestInFieldAgreesWithBruteForce) {
  const StarListSky& sky = synthetic_sky();
  const PinholeCamera cam;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat3 c_si = rotation_from_vector(Vec3(u(rng), u(rng), u(rng)) * 0.5);
    std::array<FieldStar, 10> out;
    const int n = sky.brightest_in_field(c_si, cam, 8.5, out);
    std::vector<const SkyStar*> brute;
    for (const SkyStar& s : sky.stars()) {
      if (s.v_mag <= 8.5 && cam.in_field(c_si * s.dir_i)) brute.push_back(&s);
      if (brute.size() == 10) break;
    }
    ASSERT_EQ(n, static_cast<int>(brute.size()));
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(out[static_cast<std::size_t>(i)].id, brute[static_cast<std::size_t>(i)]->id);
      EXPECT_TRUE(cam.in_field(out[static_cast<std::size_t>(i)].s_s));
    }
  }
}

TEST(MonteCarlo, TiltModelsDrawTheStatedTilts) {
  SweepConfig config;
  Xoshiro256pp rng(3);
  for (TiltModel model : {TiltModel::kUniformAngle, TiltModel::kUniformCap, TiltModel::kFixedAngle}) {
    OrientationSpec spec;
    spec.tilt_model = model;
    spec.tilt_rad = 10.0 * kRadPerDeg;
    double sum = 0.0;
    for (int j = 0; j < 400; ++j) {
      const Geometry g = make_geometry(synthetic_sky(), config, spec, j, rng);
      ASSERT_EQ(g.status, Status::kOk);
      EXPECT_EQ(g.clean.n_stars, 10);
      EXPECT_LE(g.tilt_rad, spec.tilt_rad + 1e-9) << to_string(model);
      if (model == TiltModel::kFixedAngle) {
        EXPECT_NEAR(g.tilt_rad, spec.tilt_rad, 1e-9);
      }
      sum += g.tilt_rad / spec.tilt_rad;
    }
    // Mean tilt / max: 1/2 for uniform in angle, 2/3 for uniform over the cap, 1 when fixed.
    const double expect = model == TiltModel::kUniformAngle ? 0.5
                          : model == TiltModel::kUniformCap ? 2.0 / 3.0
                                                            : 1.0;
    EXPECT_NEAR(sum / 400.0, expect, 0.04) << to_string(model);
  }
}

TEST(MonteCarlo, ResultsDoNotDependOnTheThreadCount) {
  SweepConfig config;
  OrientationSpec orient;
  const std::vector<StepSpec> steps = equal_noise_steps(config, 6, 10.0, 500.0, 1, 50);
  config.threads = 1;
  const auto one = run_sweep(synthetic_sky(), config, orient, steps, {}, {});
  config.threads = 3;
  const auto three = run_sweep(synthetic_sky(), config, orient, steps, {}, {});
  ASSERT_EQ(one.size(), three.size());
  for (std::size_t k = 0; k < one.size(); ++k) {
    EXPECT_EQ(one[k].n_fixes, 50);
    EXPECT_EQ(one[k].emp_cov_m2, three[k].emp_cov_m2);
    EXPECT_EQ(one[k].pred_cov_m2, three[k].pred_cov_m2);
  }
}

TEST(PerformanceMap, SplitReadsOffTheLineOfEqualContribution) {
  NoiseSplit s;
  s.star_m2_per_arcsec2 = 900.0;
  s.incl_m2_per_arcsec2 = 1600.0;
  EXPECT_NEAR(s.ratio(), 4.0 / 3.0, 1e-12);
  const double star = s.star_arcsec_for(100.0), incl = s.incl_arcsec_for(100.0);
  EXPECT_NEAR(star / incl, s.ratio(), 1e-12);
  EXPECT_NEAR(s.sigma_geo_m(star, incl), 100.0, 1e-9);
  // Equal contributions on the line.
  EXPECT_NEAR(s.star_m2_per_arcsec2 * star * star, s.incl_m2_per_arcsec2 * incl * incl, 1e-9);
}

// The map's empirical scatter gives the same split as the covariance model (strapdown tilts).
TEST(PerformanceMap, EmpiricalSplitAgreesWithPrediction) {
  SweepConfig config;
  OrientationSpec orient;
  orient.tilt_model = TiltModel::kUniformAngle;
  orient.tilt_rad = 10.0 * kRadPerDeg;
  const auto pool = draw_pool(synthetic_sky(), config, orient, 100, 9);
  const std::vector<StepSpec> steps = grid_steps(5, 0.5, 20.0);
  const auto results = run_sweep(synthetic_sky(), config, orient, steps, pool, {});
  const NoiseSplit pred = predicted_split(pool), emp = empirical_split(steps, results);
  EXPECT_EQ(pred.n, 100);
  EXPECT_NEAR(emp.star_m2_per_arcsec2 / pred.star_m2_per_arcsec2, 1.0, 0.15);
  EXPECT_NEAR(emp.incl_m2_per_arcsec2 / pred.incl_m2_per_arcsec2, 1.0, 0.15);
  // A map point is the RMS over the pool of the per-geometry predictions.
  const StepResult& r = results[12];
  EXPECT_NEAR(std::sqrt(r.pred_cov_m2.trace()),
              pred.sigma_geo_m(steps[12].sigma_star_rad * kArcsecPerRad,
                               steps[12].sigma_incl_rad * kArcsecPerRad),
              0.02 * std::sqrt(r.pred_cov_m2.trace()));
}

// On Mars and the Moon (docs/bodies.md): metres on the body's own surface, and at the paper's
// noise (7.2" star, 3.6" inclinometer) the reported sigma_geo within 10 % of the scatter.
TEST(MonteCarlo, OnMarsAndTheMoonSigmaGeoMatchesTheScatter) {
  struct Case {
    const astro::Body* body;
    double lat_deg;
    double metres_per_arcsec;
  };
  const Case cases[] = {{&astro::kMarsBody, 18.4447, 16.4}, {&astro::kMoonBody, 0.6875, 8.4}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.body->name);
    SweepConfig config;
    config.surface = c.body->surface;
    config.lat_rad = astro::planetographic_from_planetocentric_rad(c.body->surface, c.lat_deg * kRadPerDeg, 0.0);
    EXPECT_NEAR(noise_m_from_rad(config, kRadPerArcsec), c.metres_per_arcsec, 0.05);
    OrientationSpec orient;
    orient.random_sky = true;
    const StepSpec step{7.2 * kRadPerArcsec, 3.6 * kRadPerArcsec, 20, 200, false};
    const auto results = run_sweep(synthetic_sky(), config, orient, {&step, 1}, {}, {});
    ASSERT_EQ(results.size(), 1u);
    const StepResult& r = results.front();
    EXPECT_GE(r.n_fixes, 3900);
    const double pred = std::sqrt(r.pred_cov_m2.trace()), emp = std::sqrt(r.emp_cov_m2.trace());
    std::printf("%s: sigma_geo predicted %.1f m, scatter %.1f m (%d fixes)\n", c.body->name, pred, emp,
                r.n_fixes);
    EXPECT_NEAR(pred / emp, 1.0, 0.10);
  }
}

// The ziggurat's deviates have the moments and tails of N(0, 1).
TEST(Random, ZigguratIsStandardNormal) {
  Xoshiro256pp rng(11);
  const NormalZiggurat& n01 = standard_normal();
  constexpr int kN = 2000000;
  double m1 = 0, m2 = 0, m4 = 0;
  int beyond_2 = 0, beyond_3p5 = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = n01(rng);
    m1 += x;
    m2 += x * x;
    m4 += x * x * x * x;
    beyond_2 += std::fabs(x) > 2.0;
    beyond_3p5 += std::fabs(x) > 3.5;  // only the tail routine makes these
  }
  EXPECT_NEAR(m1 / kN, 0.0, 0.003);
  EXPECT_NEAR(m2 / kN, 1.0, 0.003);
  EXPECT_NEAR(m4 / kN, 3.0, 0.03);
  EXPECT_NEAR(beyond_2 / double(kN), 0.0455003, 0.0005);
  EXPECT_NEAR(beyond_3p5 / double(kN), 4.6525e-4, 0.5e-4);
  double u_sum = 0;
  for (int i = 0; i < 100000; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    u_sum += u;
  }
  EXPECT_NEAR(u_sum / 100000, 0.5, 0.003);
}
