// The built-in catalog as the Monte Carlo's sky: every V <= 9 star, brightest first, at its
// catalog direction; and the covariance model's accuracy over the Fig. 7 sweep on the real sky.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "catalog/catalog.hpp"
#include "sim/catalog_sky.hpp"
#include "sim/montecarlo.hpp"
#include "sim/performance_map.hpp"

using namespace dss;
using namespace dss::sim;

namespace {
const StarListSky& catalog_sky() {
  static const StarListSky sky = make_catalog_sky(9.0);
  return sky;
}
}  // namespace

TEST(CatalogSky, HoldsTheCatalogBrightestFirst) {
  const auto stars = catalog_sky().stars();
  EXPECT_EQ(stars.size(), catalog::size());
  EXPECT_GT(stars.size(), 100000u);
  EXPECT_TRUE(std::is_sorted(stars.begin(), stars.end(),
                             [](const SkyStar& a, const SkyStar& b) { return a.v_mag < b.v_mag; }));
  // Sirius: V = -1.46, RA 101.2872 deg, Dec -16.7161 deg (ICRS).
  const SkyStar& sirius = stars.front();
  EXPECT_NEAR(sirius.v_mag, -1.46, 0.05);
  const double ra = 101.2872 * kRadPerDeg, dec = -16.7161 * kRadPerDeg;
  const Vec3 expect(std::cos(dec) * std::cos(ra), std::cos(dec) * std::sin(ra), std::sin(dec));
  EXPECT_LT((sirius.dir_i - expect).norm(), 1e-5);
  catalog::CatalogEntry e{};
  ASSERT_TRUE(catalog::find_by_id(sirius.id, e));
  EXPECT_NEAR(e.v_mag, sirius.v_mag, 1e-6);
}

TEST(CatalogSky, FieldsHoldTenStarsAlmostEverywhere) {
  SweepConfig config;
  OrientationSpec spec;
  spec.random_sky = true;
  spec.tilt_model = TiltModel::kUniformCap;
  spec.tilt_rad = 80.0 * kRadPerDeg;  // most of the sky above the site
  const auto pool = draw_pool(catalog_sky(), config, spec, 500, 4);
  int ten = 0;
  for (const Geometry& g : pool) ten += g.clean.n_stars == 10;
  EXPECT_GE(ten, 495);  // a 20 x 15 deg field holds hundreds of V <= 9 stars
}

// The acceptance test on the real sky (quick size): median predicted / empirical within
// 5 % for sigma_geo and within 10 % for north and east.
TEST(CatalogSky, CovarianceModelMatchesTheFig7Sweep) {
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
