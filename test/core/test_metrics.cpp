#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "core/metrics.hpp"

using namespace dss;

TEST(Metrics, HandWorkedTwoOrientations) {
  // Truth at (0, 0). Orientation 1: two fixes 1e-6 rad north and south of (lat 2e-6, 0), so
  // its mean is 2e-6 rad north. Orientation 2: one fix 3e-6 rad east.
  const double d = 1e-6;
  const std::array<PositionFix, 3> fixes = {{{3 * d, 0.0, 1}, {1 * d, 0.0, 1}, {0.0, 3 * d, 2}}};
  std::array<OrientationMean, 4> scratch;
  CalibrationMetrics m;
  ASSERT_EQ(compute_metrics(fixes, 0.0, 0.0, kWgs84, scratch, m), Status::kOk);
  EXPECT_EQ(m.n_orientations, 2);
  EXPECT_NEAR(m.sigma_w_rad, std::sqrt((d * d + d * d + 0.0) / 3.0), 1e-15);
  EXPECT_NEAR(m.sigma_b_rad, std::sqrt((4 * d * d + 9 * d * d) / 2.0), 1e-15);
  EXPECT_NEAR(m.sigma_t_rad, std::sqrt((9 * d * d + d * d + 9 * d * d) / 3.0), 1e-15);
  EXPECT_NEAR(m.sigma_t_m, m.sigma_t_rad * mean_radius_m(kWgs84, 0.0), 1e-9);
}

TEST(Metrics, ErrorsAreValues) {
  std::array<OrientationMean, 1> scratch;
  CalibrationMetrics m;
  EXPECT_EQ(compute_metrics({}, 0.0, 0.0, kWgs84, scratch, m), Status::kNoData);
  const std::array<PositionFix, 2> two = {{{0.0, 0.0, 1}, {0.0, 0.0, 2}}};
  EXPECT_EQ(compute_metrics(two, 0.0, 0.0, kWgs84, scratch, m), Status::kTooManyStars);
  const std::array<PositionFix, 1> bad = {{{NAN, 0.0, 1}}};
  EXPECT_EQ(compute_metrics(bad, 0.0, 0.0, kWgs84, scratch, m), Status::kInvalidInput);
}
