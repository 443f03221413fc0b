// The host catalog (V <= 9): known stars decoded right, the id scheme, lookup round trips, and
// the source's star counts against published counts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "catalog/catalog.hpp"
#include "catalog_test_util.hpp"

using namespace dss;
using namespace dss::catalog;
using namespace dss::catalog::testing;

namespace {

// J2000 positions (SIMBAD) with Hipparcos (1997) proper motions, parallaxes and V. The source
// file rounds RA to 0.01 s, Dec to 0.1", motions and parallax to 0.1 mas(/yr), V to 0.01 mag.
const KnownStar kKnown[] = {
    // name        RA h m s               Dec ° ' "                pmra      pmdec     plx     V
    {"Sirius",     6, 45, 8.91728,   -1, 16, 42, 58.0171,   -546.01, -1223.08, 379.21, -1.44f},
    {"Vega",      18, 36, 56.33635,  +1, 38, 47, 1.2802,     201.02,   287.46, 128.93,  0.03f},
    {"Polaris",    2, 31, 49.09456,  +1, 89, 15, 50.7923,     44.22,   -11.74,   7.56,  1.97f},
    {"Betelgeuse", 5, 55, 10.30536,  +1, 7, 24, 25.4304,      27.33,    10.86,   7.63,  0.45f},
    {"Arcturus",  14, 15, 39.67207,  +1, 19, 10, 56.673,   -1093.45, -1999.40,  88.85, -0.05f},
};

}  // namespace

TEST(CatalogHost, HoldsTheWholeSource) {
  EXPECT_EQ(size(), 125982u);  // every record of stars.dat (V <= 8.99)
  EXPECT_FLOAT_EQ(magnitude_limit(), 9.0f);
  // 12-byte records, the band index, and 539 stars' motions in 16-byte exceptions.
  EXPECT_EQ(table_bytes(), size() * 12u + 181u * 4u + 539u * 16u);
  std::printf("host catalog: %zu stars, %zu bytes of constant data (%.2f bytes a star)\n", size(),
              table_bytes(), static_cast<double>(table_bytes()) / static_cast<double>(size()));
}

TEST(CatalogHost, KnownStarsMatchTheLiteratureToTheFilesPrecision) {
  for (const KnownStar& k : kKnown) {
    SCOPED_TRACE(k.name);
    CatalogEntry e{};
    ASSERT_TRUE(find_by_id(expected_id(k), e)) << "id " << expected_id(k);
    // One unit of the source's last digit.
    EXPECT_NEAR(e.ra_rad, k.ra_rad(), 0.01 * 15.0 * kRadPerArcsec);
    EXPECT_NEAR(e.dec_rad, k.dec_rad(), 0.1 * kRadPerArcsec);
    EXPECT_NEAR(e.pmra_rad_per_yr * kMasPerRad, k.pmra_mas, 0.1);
    EXPECT_NEAR(e.pmdec_rad_per_yr * kMasPerRad, k.pmdec_mas, 0.1);
    EXPECT_NEAR(e.parallax_rad * kMasPerRad, k.plx_mas, 0.1);
    EXPECT_NEAR(e.v_mag, k.v_mag, 0.0051f);
  }
}

TEST(CatalogHost, SiriusKeepsTheSourceDigitsExactly) {
  // stars.dat: 064508.92 -164258.0 -000546.0-001223.100379.2 -1.44
  CatalogEntry e{};
  ASSERT_TRUE(find_by_id(make_id(7328, 10128, 0), e));
  EXPECT_DOUBLE_EQ(e.ra_rad * kMasPerRad, (6.0 * 3600 + 45 * 60 + 8.92) * 15000.0);
  EXPECT_DOUBLE_EQ(e.dec_rad * kMasPerRad, -(16.0 * 3600 + 42 * 60 + 58.0) * 1000.0);
  EXPECT_NEAR(e.pmra_rad_per_yr * kMasPerRad, -546.0, 1e-9);
  EXPECT_NEAR(e.pmdec_rad_per_yr * kMasPerRad, -1223.1, 1e-9);
  EXPECT_NEAR(e.parallax_rad * kMasPerRad, 379.2, 1e-9);
  EXPECT_FLOAT_EQ(e.v_mag, -1.44f);
  EXPECT_NEAR(e.ra_rad * kDegPerRad, 101.2872, 5e-5);
  EXPECT_NEAR(e.dec_rad * kDegPerRad, -16.7161, 5e-5);
}

TEST(CatalogHost, IdsAreUniqueSortedAndFollowTheDocumentedScheme) {
  std::uint32_t previous = 0;
  for (std::size_t i = 0; i < size(); ++i) {
    CatalogEntry e{};
    ASSERT_TRUE(entry_at(i, e));
    if (i > 0) {
      ASSERT_LT(previous, e.id) << "index " << i;
    }
    previous = e.id;
    // The id is the entry's own 0.01° cell (computed here from the decoded position).
    const IdCell c = decode_id(e.id);
    const double ra_mas = std::round(e.ra_rad * kMasPerRad);
    const double dec90_mas = std::round(e.dec_rad * kMasPerRad) + 324e6;
    ASSERT_EQ(c.ra_cell, static_cast<std::uint32_t>(ra_mas / 36000.0)) << e.id;
    ASSERT_EQ(c.zone, std::min(17999u, static_cast<std::uint32_t>(dec90_mas / 36000.0))) << e.id;
    ASSERT_LT(c.rank, 4u);
    ASSERT_EQ(make_id(c.zone, c.ra_cell, c.rank), e.id);
  }
}

TEST(CatalogHost, RanksNumberEachCellFromTheBrightest) {
  int shared_cells = 0;
  for (std::size_t i = 1; i < size(); ++i) {
    CatalogEntry a{}, b{};
    ASSERT_TRUE(entry_at(i - 1, a));
    ASSERT_TRUE(entry_at(i, b));
    const IdCell ca = decode_id(a.id), cb = decode_id(b.id);
    if (ca.zone == cb.zone && ca.ra_cell == cb.ra_cell) {
      ++shared_cells;
      EXPECT_EQ(cb.rank, ca.rank + 1);
      EXPECT_LE(a.v_mag, b.v_mag);
    } else {
      EXPECT_EQ(cb.rank, 0u) << b.id;
    }
  }
  EXPECT_GT(shared_cells, 0);  // close pairs exist (e.g. alpha Centauri A and B)
}

TEST(CatalogHost, EveryIdRoundTrips) {
  for (std::size_t i = 0; i < size(); ++i) {
    CatalogEntry e{}, f{};
    ASSERT_TRUE(entry_at(i, e));
    ASSERT_TRUE(find_by_id(e.id, f)) << e.id;
    ASSERT_EQ(f.id, e.id);
    ASSERT_EQ(f.ra_rad, e.ra_rad);
    ASSERT_EQ(f.dec_rad, e.dec_rad);
    ASSERT_EQ(f.pmra_rad_per_yr, e.pmra_rad_per_yr);
    ASSERT_EQ(f.pmdec_rad_per_yr, e.pmdec_rad_per_yr);
    ASSERT_EQ(f.parallax_rad, e.parallax_rad);
    ASSERT_EQ(f.v_mag, e.v_mag);
  }
}

TEST(CatalogHost, UnknownIdsAreNotFoundAndLeaveTheOutputUntouched) {
  CatalogEntry sentinel{};
  sentinel.id = 77;
  sentinel.v_mag = 42.0f;
  CatalogEntry out = sentinel;
  EXPECT_FALSE(find_by_id(make_id(7328, 10128, 3), out));  // Sirius' cell holds one star
  EXPECT_FALSE(find_by_id(0xFFFFFFFFu, out));               // zone out of range
  EXPECT_FALSE(find_by_id(make_id(0, 0, 0), out));
  EXPECT_FALSE(entry_at(size(), out));
  EXPECT_EQ(out.id, 77u);
  EXPECT_EQ(out.v_mag, 42.0f);
}

TEST(CatalogHost, StarCountsPerMagnitudeMatchPublishedCounts) {
  // Cumulative counts of stars brighter than V (Allen's Astrophysical Quantities: about 4 800
  // to V = 6, 14 000 to 7, 41 000 to 8, 121 000 to 9) and the Yale Bright Star Catalogue
  // (9 096 stars, V <= 6.5). A parser that misread magnitudes would miss these by far more.
  std::vector<float> mags;
  for (std::size_t i = 0; i < size(); ++i) {
    CatalogEntry e{};
    ASSERT_TRUE(entry_at(i, e));
    mags.push_back(e.v_mag);
  }
  const auto count_to = [&](float v) {
    long n = 0;
    for (float m : mags) n += m <= v ? 1 : 0;
    return static_cast<double>(n);
  };
  std::printf("N(V<=m): 4:%g 5:%g 6:%g 6.5:%g 7:%g 8:%g 9:%g\n", count_to(4), count_to(5), count_to(6),
              count_to(6.5f), count_to(7), count_to(8), count_to(9));
  EXPECT_NEAR(count_to(6.0f) / 4800.0, 1.0, 0.15);
  EXPECT_NEAR(count_to(7.0f) / 14000.0, 1.0, 0.15);
  EXPECT_NEAR(count_to(8.0f) / 41000.0, 1.0, 0.15);
  EXPECT_NEAR(count_to(9.0f) / 121000.0, 1.0, 0.15);
  EXPECT_NEAR(count_to(6.5f) / 9096.0, 1.0, 0.05);
  // The brightest star is Sirius at -1.44; none is brighter.
  float brightest = 99.0f;
  for (float m : mags) brightest = std::min(brightest, m);
  EXPECT_FLOAT_EQ(brightest, -1.44f);
}

TEST(CatalogHost, PositionsCoverTheSkyUniformlyInSolidAngle) {
  // Half the sky by solid angle lies at |Dec| < 30°; an error in the sign or offset of Dec
  // would pile stars up in one hemisphere.
  long north = 0, low = 0;
  for (std::size_t i = 0; i < size(); ++i) {
    CatalogEntry e{};
    ASSERT_TRUE(entry_at(i, e));
    north += e.dec_rad > 0 ? 1 : 0;
    low += std::fabs(e.dec_rad) < kPi / 6 ? 1 : 0;
  }
  const double n = static_cast<double>(size());
  EXPECT_NEAR(static_cast<double>(north) / n, 0.5, 0.05);
  EXPECT_NEAR(static_cast<double>(low) / n, 0.5, 0.08);
}
