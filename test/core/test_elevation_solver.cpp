#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <Eigen/Geometry>

#include "core/elevation_solver.hpp"
#include "core/frames.hpp"
#include "core/geodesy.hpp"
#include "sim/synthetic_frame.hpp"

using namespace dss;

namespace {

sim::SyntheticScene random_scene(std::mt19937_64& rng, double max_tilt_rad) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  sim::SyntheticScene s;
  s.lat_rad = std::asin(u(rng));
  s.lon_rad = u(rng) * kPi;
  s.heading_rad = u(rng) * kPi;
  // Tilt up to max_tilt in a random direction.
  const double tilt = std::fabs(u(rng)) * max_tilt_rad, dir = u(rng) * kPi;
  s.beta_rad = tilt * std::cos(dir);
  s.gamma_rad = tilt * std::sin(dir);
  // A 15 deg square field.
  s.half_fov_x_rad = s.half_fov_y_rad = 7.5 * kRadPerDeg;
  return s;
}

}  // namespace

TEST(ElevationSolver, NoiseFreeRandomGeometriesRecoverSite) {
  std::mt19937_64 rng(2022);
  std::uniform_int_distribution<int> n_stars(3, kMaxStars);
  StarBatch batch;
  double worst = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    sim::SyntheticScene s = random_scene(rng, 15.0 * kRadPerDeg);
    // Random sensor mounting too: C_SA need not be the identity.
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    s.c_sa = Eigen::AngleAxisd(u(rng), Vec3(1, 2, 3).normalized()).toRotationMatrix();
    sim::make_synthetic_batch(s, n_stars(rng), rng, batch);
    for (int unit_norm = 0; unit_norm < 2; ++unit_norm) {
      GravitySolution sol;
      const Status st = unit_norm ? solve_gravity_unit_norm(batch, SolveOptions{}, sol)
                                  : solve_gravity(batch, SolveOptions{}, sol);
      ASSERT_EQ(st, Status::kOk) << "trial " << trial << " stars " << batch.n_stars;
      const GeoAngles ll = lat_lon_from_gravity_f(sol.g_f);
      const double err = great_circle_rad(ll.lat_rad, ll.lon_rad, s.lat_rad, s.lon_rad);
      worst = std::fmax(worst, err);
      EXPECT_LT(err, 1e-9) << "trial " << trial << " stars " << batch.n_stars
                           << " cond " << sol.condition;
    }
  }
  RecordProperty("worst_error_rad", std::to_string(worst));
}

TEST(ElevationSolver, UnitNormCostNeverAboveNormalisedUnconstrained) {
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<int> n_stars(3, 30);
  std::uniform_real_distribution<double> log_sigma(-6.0, -2.0);
  StarBatch batch;
  int strictly_better = 0, ill_conditioned = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    sim::SyntheticScene s = random_scene(rng, 15.0 * kRadPerDeg);
    s.sigma_star_rad = std::pow(10.0, log_sigma(rng));
    s.sigma_incl_rad = std::pow(10.0, log_sigma(rng));
    sim::make_synthetic_batch(s, n_stars(rng), rng, batch);
    GravitySolution free_sol, unit_sol;
    const Status st = solve_gravity(batch, SolveOptions{}, free_sol);
    if (st == Status::kIllConditioned) {  // a few nearly collinear 3- or 4-star draws
      ++ill_conditioned;
      continue;
    }
    ASSERT_EQ(st, Status::kOk);
    ASSERT_EQ(solve_gravity_unit_norm(batch, SolveOptions{}, unit_sol), Status::kOk);
    EXPECT_NEAR(unit_sol.g_f.norm(), 1.0, 1e-14);
    // The stationarity condition H g - b = L g holds at the constrained optimum.
    const double normalised_cost = elevation_cost(batch, free_sol.g_f);
    EXPECT_LE(unit_sol.cost, normalised_cost * (1.0 + 1e-12) + 1e-30) << "trial " << trial;
    if (unit_sol.cost < normalised_cost * (1.0 - 1e-9)) ++strictly_better;
  }
  EXPECT_GT(strictly_better, 100);  // the constraint matters once there is noise
  EXPECT_LT(ill_conditioned, 30);   // under 1 % of random 3-30 star frames in a 15 deg field
  std::printf("unit-norm vs normalised: %d of 3000 strictly better, %d ill-conditioned draws\n",
              strictly_better, ill_conditioned);
}

TEST(ElevationSolver, UnitNormIsTheGlobalMinimumOnTheSphere) {
  // Brute force over a fine grid around the solution and far from it: nothing lower.
  std::mt19937_64 rng(5);
  StarBatch batch;
  for (int trial = 0; trial < 20; ++trial) {
    sim::SyntheticScene s = random_scene(rng, 10.0 * kRadPerDeg);
    s.sigma_star_rad = 1e-3;
    s.sigma_incl_rad = 1e-3;
    sim::make_synthetic_batch(s, 5, rng, batch);
    GravitySolution sol;
    ASSERT_EQ(solve_gravity_unit_norm(batch, SolveOptions{}, sol), Status::kOk);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 20000; ++k) {
      const Vec3 g = Vec3(u(rng), u(rng), u(rng)).normalized();
      EXPECT_GE(elevation_cost(batch, g), sol.cost * (1.0 - 1e-12));
    }
  }
}

TEST(ElevationSolver, HardCaseWithZeroComponentAlongSmallestEigenvector) {
  // gamma = 0 for every star with stars spread over the sky: b = 0, so every unit g that
  // minimises g^T H g is optimal: the smallest eigenvector. The solver must not divide by zero.
  StarBatch batch;
  ASSERT_EQ(batch.reset(4, 1), Status::kOk);
  const Vec3 dirs[4] = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 1).normalized()};
  for (int i = 0; i < 4; ++i) batch.set_star(i, dirs[i], Vec3(1, 0, 0), 0);
  batch.set_gravity(0, Vec3(0, 1, 0));  // orthogonal to every s_S: gamma = 0
  GravitySolution sol;
  ASSERT_EQ(solve_gravity_unit_norm(batch, SolveOptions{}, sol), Status::kOk);
  EXPECT_NEAR(sol.g_f.norm(), 1.0, 1e-14);
  // Smallest eigenvalue of I + 1/3 [1 1 1]^T[1 1 1] is 1 (any vector orthogonal to [1 1 1]).
  EXPECT_NEAR(sol.cost, 1.0, 1e-12);
}

TEST(ElevationSolver, BadInputsGiveStatusAndLeaveOutputUntouched) {
  std::mt19937_64 rng(1);
  StarBatch batch;
  sim::SyntheticScene s = random_scene(rng, 0.1);
  GravitySolution sentinel;
  sentinel.condition = -123.0;

  auto expect_fail = [&](const StarBatch& b, Status want) {
    GravitySolution out = sentinel;
    EXPECT_EQ(solve_gravity(b, SolveOptions{}, out), want);
    EXPECT_EQ(out.condition, -123.0);
    EXPECT_EQ(solve_gravity_unit_norm(b, SolveOptions{}, out), want);
    EXPECT_EQ(out.condition, -123.0);
  };

  sim::make_synthetic_batch(s, 2, rng, batch);
  expect_fail(batch, Status::kTooFewStars);

  sim::make_synthetic_batch(s, 10, rng, batch);
  StarBatch nan_batch = batch;
  nan_batch.star_f(3, 1) = std::numeric_limits<double>::quiet_NaN();
  expect_fail(nan_batch, Status::kInvalidInput);

  StarBatch zero_batch = batch;
  zero_batch.star_s.row(2).setZero();
  expect_fail(zero_batch, Status::kInvalidInput);

  StarBatch zero_g = batch;
  zero_g.gravity_s[0].setZero();
  expect_fail(zero_g, Status::kInvalidInput);

  StarBatch bad_frame = batch;
  bad_frame.frame[4] = 3;
  expect_fail(bad_frame, Status::kInvalidInput);

  // Coplanar stars: all on one great circle (a plane through the origin).
  StarBatch coplanar = batch;
  for (int i = 0; i < coplanar.n_stars; ++i) {
    const double a = 0.1 * i;
    coplanar.star_f.row(i) = Vec3(std::cos(a), std::sin(a), 0.0).transpose();
  }
  expect_fail(coplanar, Status::kIllConditioned);

  // Nearly coplanar: beyond the configured condition limit.
  StarBatch nearly = coplanar;
  nearly.star_f.row(0) = Vec3(1.0, 0.0, 1e-9).normalized().transpose();
  expect_fail(nearly, Status::kIllConditioned);

  // One star repeated (rank 1): det and adjugate are both rounding noise, so their quotient must
  // not pass for an inverse. Every star vector of a real frame, 3 to 10 copies.
  for (int copies = 3; copies <= 10; ++copies) {
    for (int which = 0; which < batch.n_stars; ++which) {
      StarBatch repeated = batch;
      ASSERT_EQ(repeated.reset(copies, 1), Status::kOk);
      for (int i = 0; i < copies; ++i) {
        repeated.star_f.row(i) = batch.star_f.row(which);
        repeated.star_s.row(i) = batch.star_s.row(which);
        repeated.frame[static_cast<std::size_t>(i)] = 0;
      }
      expect_fail(repeated, Status::kIllConditioned);
    }
  }

  // A cluster of stars within one arcminute: solvable on paper, far beyond the default limit.
  StarBatch cluster = batch;
  const Vec3 centre = batch.star_f.row(0).transpose();
  const Vec3 e1 = centre.unitOrthogonal(), e2 = centre.cross(e1);
  for (int i = 0; i < cluster.n_stars; ++i) {
    const double a = 2.0 * kPi * i / cluster.n_stars, r = 30.0 * kRadPerArcsec;
    cluster.star_f.row(i) = (centre + r * (std::cos(a) * e1 + std::sin(a) * e2)).normalized().transpose();
  }
  expect_fail(cluster, Status::kIllConditioned);

  EXPECT_EQ(batch.reset(kMaxStars + 1, 1), Status::kTooManyStars);
  EXPECT_EQ(batch.reset(3, kMaxFrames + 1), Status::kTooManyStars);
}

TEST(ElevationSolver, ConditionFigureReported) {
  std::mt19937_64 rng(3);
  StarBatch batch;
  sim::make_synthetic_batch(random_scene(rng, 0.1), 10, rng, batch);
  GravitySolution sol;
  ASSERT_EQ(solve_gravity(batch, SolveOptions{}, sol), Status::kOk);
  EXPECT_GT(sol.condition, 10.0);   // a narrow field is never well conditioned
  EXPECT_LT(sol.condition, 1e6);
  SolveOptions strict;
  strict.max_condition = 2.0;
  EXPECT_EQ(solve_gravity(batch, strict, sol), Status::kIllConditioned);
}
