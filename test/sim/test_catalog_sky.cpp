// The built-in catalog as the Monte Carlo's sky: every V <= 9 star, brightest first, at its
// catalog direction, with ten stars in almost every field.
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
