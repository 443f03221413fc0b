// The covariance model (eq. 46-52) against a Monte Carlo of the measurement noise at a fixed
// geometry: sigma_geo and each principal axis of the north/east covariance within 10 %.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "core/covariance.hpp"
#include "core/elevation_solver.hpp"
#include "core/frames.hpp"
#include "core/geodesy.hpp"
#include "core/inclinometer_model.hpp"
#include "sim/synthetic_frame.hpp"

using namespace dss;

namespace {

struct Geometry {
  StarBatch clean;
  std::array<Vec3, kMaxFrames> g_a_true{};
  Mat3 c_sa = Mat3::Identity();
  double lat = 0, lon = 0;
};

Geometry make_geometry(int frames, int stars_per_frame, double tilt_deg, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Geometry geo;
  geo.lat = 0.7;
  geo.lon = -1.2;
  geo.clean.reset(frames * stars_per_frame, frames);
  for (int k = 0; k < frames; ++k) {
    sim::SyntheticScene s;
    s.lat_rad = geo.lat;
    s.lon_rad = geo.lon;
    s.heading_rad = u(rng) * kPi;
    s.beta_rad = tilt_deg * kRadPerDeg * u(rng);
    s.gamma_rad = tilt_deg * kRadPerDeg * u(rng);
    const sim::SyntheticTruth t =
        sim::fill_synthetic_frame(s, k * stars_per_frame, stars_per_frame, k, rng, geo.clean);
    geo.g_a_true[static_cast<std::size_t>(k)] = t.g_a;
  }
  return geo;
}

struct Comparison {
  Mat2 predicted, empirical;
};

Comparison run(const Geometry& geo, const NoiseModel& noise, int trials, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  GravitySolution sol;
  EXPECT_EQ(solve_gravity(geo.clean, SolveOptions{}, sol), Status::kOk);
  FixCovariance pred;
  EXPECT_EQ(fix_covariance(geo.clean, sol, noise, kWgs84, pred), Status::kOk);
  Mat2 sum = Mat2::Zero();
  StarBatch noisy = geo.clean;
  for (int t = 0; t < trials; ++t) {
    for (int i = 0; i < noisy.n_stars; ++i) {
      const Vec3 s = geo.clean.star_s.row(i).transpose();
      noisy.star_s.row(i) = sim::perturb_direction(s, noise.sigma_star_rad, rng).transpose();
    }
    for (int k = 0; k < noisy.n_frames; ++k) {
      double tx, ty;
      angles_from_gravity_a(geo.g_a_true[static_cast<std::size_t>(k)], tx, ty);
      Vec3 g_a;
      EXPECT_EQ(gravity_a_from_angles(tx + noise.sigma_incl_rad * n01(rng),
                                      ty + noise.sigma_incl_rad * n01(rng), g_a),
                Status::kOk);
      noisy.set_gravity(k, geo.c_sa * g_a);
    }
    GravitySolution s;
    EXPECT_EQ(solve_gravity(noisy, SolveOptions{}, s), Status::kOk);
    const GeoAngles ll = lat_lon_from_gravity_f(s.g_f);
    const Vec2 ne = north_east_offset_m(kWgs84, geo.lat, geo.lon, ll.lat_rad, ll.lon_rad);
    sum += ne * ne.transpose();
  }
  return {pred.cov_north_east_m2, sum / trials};
}

void expect_agree(const Comparison& c, double tol) {
  const double sg_pred = std::sqrt(c.predicted.trace());
  const double sg_emp = std::sqrt(c.empirical.trace());
  EXPECT_NEAR(sg_pred / sg_emp, 1.0, tol) << "sigma_geo predicted " << sg_pred << " m, empirical "
                                          << sg_emp << " m";
  const Vec2 lp = Eigen::SelfAdjointEigenSolver<Mat2>(c.predicted).eigenvalues();
  const Vec2 le = Eigen::SelfAdjointEigenSolver<Mat2>(c.empirical).eigenvalues();
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(std::sqrt(lp(i) / le(i)), 1.0, tol)
        << "principal axis " << i << ": predicted " << std::sqrt(lp(i)) << " m, empirical "
        << std::sqrt(le(i)) << " m";
  }
}

}  // namespace

TEST(CovarianceMonteCarlo, SingleFrameEqualNoise) {
  const Geometry geo = make_geometry(1, 10, 2.0, 11);
  expect_agree(run(geo, {7.2 * kRadPerArcsec, 7.2 * kRadPerArcsec}, 4000, 12), 0.10);
}

TEST(CovarianceMonteCarlo, SingleFramePaperSensorsTilted) {
  // The paper's sensors: 7.2" tracker, 0.001 deg = 3.6" inclinometer, 10 deg tilt, 10 stars.
  const Geometry geo = make_geometry(1, 10, 10.0, 21);
  expect_agree(run(geo, {7.2 * kRadPerArcsec, 3.6 * kRadPerArcsec}, 4000, 22), 0.10);
}

TEST(CovarianceMonteCarlo, StarNoiseDominated) {
  const Geometry geo = make_geometry(1, 20, 1.0, 31);
  expect_agree(run(geo, {20.0 * kRadPerArcsec, 0.5 * kRadPerArcsec}, 3000, 32), 0.10);
}

TEST(CovarianceMonteCarlo, InclinometerNoiseDominated) {
  const Geometry geo = make_geometry(1, 10, 5.0, 41);
  expect_agree(run(geo, {0.5 * kRadPerArcsec, 20.0 * kRadPerArcsec}, 3000, 42), 0.10);
}

TEST(CovarianceMonteCarlo, PooledFramesEachWithItsOwnInclinometerReading) {
  // Four frames at four headings pooled into one solve: each frame's inclinometer error is its
  // own block. Pooling must shrink the error and the model must follow it.
  const Geometry geo = make_geometry(4, 10, 3.0, 51);
  const Comparison pooled = run(geo, {7.2 * kRadPerArcsec, 7.2 * kRadPerArcsec}, 3000, 52);
  expect_agree(pooled, 0.10);
  const Geometry single = make_geometry(1, 10, 3.0, 51);
  const Comparison one = run(single, {7.2 * kRadPerArcsec, 7.2 * kRadPerArcsec}, 2000, 53);
  EXPECT_LT(pooled.empirical.trace(), one.empirical.trace());
}

TEST(Covariance, RejectsInvalidNoise) {
  const Geometry geo = make_geometry(1, 10, 2.0, 61);
  GravitySolution sol;
  ASSERT_EQ(solve_gravity(geo.clean, SolveOptions{}, sol), Status::kOk);
  FixCovariance out;
  out.sigma_geo_m = -5.0;
  EXPECT_EQ(fix_covariance(geo.clean, sol, {-1.0, 1e-5}, kWgs84, out), Status::kInvalidInput);
  EXPECT_EQ(fix_covariance(geo.clean, sol, {NAN, 1e-5}, kWgs84, out), Status::kInvalidInput);
  EXPECT_EQ(out.sigma_geo_m, -5.0);
}

TEST(Covariance, ProjectionRemovesTheNormalDirection) {
  const Geometry geo = make_geometry(1, 10, 2.0, 71);
  GravitySolution sol;
  ASSERT_EQ(solve_gravity(geo.clean, SolveOptions{}, sol), Status::kOk);
  FixCovariance c;
  ASSERT_EQ(fix_covariance(geo.clean, sol, NoiseModel{}, kWgs84, c), Status::kOk);
  EXPECT_NEAR((c.p_proj * sol.g_f).norm(), 0.0, 1e-12 * c.p_g.norm());
  // Eigenvalues of P_proj: one zero and l1, l2 (eq. 52).
  const Vec3 ev = Eigen::SelfAdjointEigenSolver<Mat3>(c.p_proj).eigenvalues();
  EXPECT_NEAR(ev(0), 0.0, 1e-9 * ev(2));
  EXPECT_NEAR(ev(1), c.l2, 1e-9 * ev(2));
  EXPECT_NEAR(ev(2), c.l1, 1e-9 * ev(2));
  EXPECT_NEAR(c.sigma_geo_rad, std::sqrt(c.l1 + c.l2), 1e-15);
}
