// The firmware path allocates nothing: solve, unit-norm solve and covariance run with Eigen's
// allocation forbidden (EIGEN_RUNTIME_NO_MALLOC, compiled into the library on the host) and with
// a counting global operator new that must not move.
#include <gtest/gtest.h>

#include <random>

#include "core/covariance.hpp"
#include "core/elevation_solver.hpp"
#include "core/metrics.hpp"
#include "sim/synthetic_frame.hpp"
#include "counting_new.hpp"

using namespace dss;

TEST(NoHeap, SolveAndCovarianceAllocateNothing) {
  std::mt19937_64 rng(4);
  sim::SyntheticScene scene;
  scene.lat_rad = 0.5;
  scene.sigma_star_rad = 3e-5;
  scene.sigma_incl_rad = 2e-5;
  StarBatch batch;
  sim::make_synthetic_batch(scene, kMaxStars, rng, batch);

  const long before = dss::test::operator_new_calls();
  Eigen::internal::set_is_malloc_allowed(false);
  GravitySolution sol, unit;
  FixCovariance cov;
  const Status a = solve_gravity(batch, SolveOptions{}, sol);
  const Status b = solve_gravity_unit_norm(batch, SolveOptions{}, unit);
  const Status c = fix_covariance(batch, sol, NoiseModel{}, kWgs84, cov);
  const double rms = rms_residual_rad(batch, sol.g_f);
  StarBatch copy = batch;  // batches are values: copying must not allocate either
  const Status d = copy.reset(10, 1);
  std::array<PositionFix, 2> fixes = {{{0.5, 0.1, 1}, {0.5, 0.1, 2}}};
  std::array<OrientationMean, 2> scratch;
  CalibrationMetrics m;
  const Status e = compute_metrics(fixes, 0.5, 0.1, kWgs84, scratch, m);
  Eigen::internal::set_is_malloc_allowed(true);
  const long after = dss::test::operator_new_calls();

  EXPECT_EQ(a, Status::kOk);
  EXPECT_EQ(b, Status::kOk);
  EXPECT_EQ(c, Status::kOk);
  EXPECT_EQ(d, Status::kOk);
  EXPECT_EQ(e, Status::kOk);
  EXPECT_GT(rms, 0.0);
  EXPECT_EQ(after, before) << "operator new called on the firmware path";
}

TEST(NoHeap, TheGuardIsLive) {
  // Proves the test above can fail: a dynamic Eigen matrix does allocate, and is counted.
  const long before = dss::test::operator_new_calls();
  void* p = ::operator new(16);
  ::operator delete(p);
  EXPECT_EQ(dss::test::operator_new_calls(), before + 1);
  EXPECT_TRUE(Eigen::internal::is_malloc_allowed());
}
