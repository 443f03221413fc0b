// The firmware catalog (V <= DSS_FIRMWARE_CATALOG_VMAX): the bright subset of the host table
// with the same ids, within its flash budget.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "catalog/catalog.hpp"
#include "catalog_test_util.hpp"

using namespace dss;
using namespace dss::catalog;
using namespace dss::catalog::testing;

TEST(CatalogFirmware, FitsItsFlashBudget) {
  std::printf("firmware catalog: %zu stars with V <= %.2f, %zu bytes of flash (%.2f bytes a star), "
              "budget %ld bytes\n",
              size(), static_cast<double>(magnitude_limit()), table_bytes(),
              static_cast<double>(table_bytes()) / static_cast<double>(size()),
              static_cast<long>(DSS_FIRMWARE_CATALOG_BUDGET_BYTES));
  EXPECT_LE(table_bytes(), static_cast<std::size_t>(DSS_FIRMWARE_CATALOG_BUDGET_BYTES));
  // 12-byte records and the band index, plus 16-byte motion exceptions for a few per cent of the
  // stars (180 of 8 874 at V <= 6.5).
  const std::size_t records = size() * 12u + 181u * 4u;
  EXPECT_GE(table_bytes(), records);
  EXPECT_LE(table_bytes(), records + size() * 16u / 25u);
  EXPECT_GT(size(), 0u);
}

TEST(CatalogFirmware, HoldsOnlyStarsWithinTheLimitSortedById) {
  std::uint32_t previous = 0;
  for (std::size_t i = 0; i < size(); ++i) {
    CatalogEntry e{}, f{};
    ASSERT_TRUE(entry_at(i, e));
    EXPECT_LE(e.v_mag, magnitude_limit() + 1e-4f);
    if (i > 0) {
      ASSERT_LT(previous, e.id);
    }
    previous = e.id;
    ASSERT_TRUE(find_by_id(e.id, f));
    ASSERT_EQ(f.id, e.id);
    ASSERT_EQ(f.ra_rad, e.ra_rad);
  }
}

TEST(CatalogFirmware, BrightStarsKeepTheirHostIds) {
  // The same ids as in the host table (ranks are assigned over the whole source).
  CatalogEntry e{};
  ASSERT_TRUE(find_by_id(make_id(7328, 10128, 0), e));  // Sirius
  EXPECT_FLOAT_EQ(e.v_mag, -1.44f);
  EXPECT_NEAR(e.pmdec_rad_per_yr * kMasPerRad, -1223.1, 1e-9);
  ASSERT_TRUE(find_by_id(make_id(12878, 27923, 0), e));  // Vega
  EXPECT_FLOAT_EQ(e.v_mag, 0.03f);
  ASSERT_TRUE(find_by_id(make_id(17926, 3795, 0), e));  // Polaris
  EXPECT_FLOAT_EQ(e.v_mag, 1.97f);
}

TEST(CatalogFirmware, IdentifiesPerturbedStars) {
  const ReferenceIdentifier ref;
  std::mt19937_64 rng(21);
  std::uniform_int_distribution<std::size_t> pick(0, size() - 1);
  const double tol = 120.0 * kRadPerArcsec;
  int matched = 0;
  for (int t = 0; t < 2000; ++t) {
    CatalogEntry truth{};
    ASSERT_TRUE(entry_at(pick(rng), truth));
    const Vec3 s = perturb(unit_from_ra_dec(truth.ra_rad, truth.dec_rad), tol / 10.0, rng);
    const IdentifyResult r = identify_by_attitude(s, truth.v_mag, tol);
    ASSERT_EQ(r.status, ref.identify(s, truth.v_mag, tol).status);
    if (r.status == IdentifyStatus::kMatched) {
      ASSERT_EQ(r.entry.id, truth.id);
      ++matched;
    }
  }
  EXPECT_GT(matched, 1900);
}
