// The acceptance test of the covariance model (paper §5, Fig. 7), at quick size, on the
// catalog sky and on the synthetic one. Seconds in Release, so labelled `slow`: it runs in the
// Release pass of scripts/test, not under the sanitizers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/catalog_sky.hpp"
#include "sim/montecarlo.hpp"
#include "sim/performance_map.hpp"
#include "sim/sky_source.hpp"

using namespace dss;
using namespace dss::sim;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

const StarListSky& synthetic_sky() {
  static const StarListSky sky = make_synthetic_sky(9.0, 1);
  return sky;
}

const StarListSky& catalog_sky() {
  static const StarListSky sky = make_catalog_sky(9.0);
  return sky;
}

}  // namespace

// Issue acceptance: over the Fig. 7 sweep (equal angular noise 6 m ... 1.8 km, one random
// orientation per step with tilt sigma 2 deg, many images each), the median of predicted /
// empirical is within 5 % of 1 for sigma_geo and within 10 % for north and east.
TEST(CovarianceAccuracy, Fig7SweepOnTheSyntheticSky) {
  SweepConfig config;
  OrientationSpec orient;  // random heading, tilt N(0, 2 deg) per axis
  const std::vector<StepSpec> steps = equal_noise_steps(config, 60, 6.0, 1800.0, 1, 250);
  const auto results = run_sweep(synthetic_sky(), config, orient, steps, {}, {});
  std::vector<double> north, east, geo;
  for (const StepResult& r : results) {
    ASSERT_EQ(r.n_fixes, 250);
    north.push_back(std::sqrt(r.pred_cov_m2(0, 0) / r.emp_cov_m2(0, 0)));
    east.push_back(std::sqrt(r.pred_cov_m2(1, 1) / r.emp_cov_m2(1, 1)));
    geo.push_back(std::sqrt(r.pred_cov_m2.trace() / r.emp_cov_m2.trace()));
  }
  EXPECT_NEAR(median(geo), 1.0, 0.05);
  EXPECT_NEAR(median(north), 1.0, 0.10);
  EXPECT_NEAR(median(east), 1.0, 0.10);
  // The sweep spans the stated range: the first and last steps' sigma_geo scale with the noise.
  EXPECT_GT(std::sqrt(results.back().emp_cov_m2.trace()) / std::sqrt(results.front().emp_cov_m2.trace()), 100.0);
}

// The acceptance test on the real sky (quick size): median predicted / empirical within
// 5 % for sigma_geo and within 10 % for north and east.
TEST(CovarianceAccuracy, Fig7SweepOnTheCatalogSky) {
  SweepConfig config;
  OrientationSpec orient;
  const auto steps = equal_noise_steps(config, 60, 6.0, 1800.0, 1, 250);
  const auto results = run_sweep(catalog_sky(), config, orient, steps, {}, {});
  std::vector<double> north, east, geo;
  for (const StepResult& r : results) {
    ASSERT_EQ(r.n_fixes, 250);
    north.push_back(std::sqrt(r.pred_cov_m2(0, 0) / r.emp_cov_m2(0, 0)));
    east.push_back(std::sqrt(r.pred_cov_m2(1, 1) / r.emp_cov_m2(1, 1)));
    geo.push_back(std::sqrt(r.pred_cov_m2.trace() / r.emp_cov_m2.trace()));
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  EXPECT_NEAR(median(geo), 1.0, 0.05);
  EXPECT_NEAR(median(north), 1.0, 0.10);
  EXPECT_NEAR(median(east), 1.0, 0.10);
}
