// The packed host table against its source, star by star: every line of KStars' stars.dat
// (read here with its own fixed-column parser, not the generator's) is in the table with its
// position, motion, parallax and V to the last digit of the file, so the packing loses nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>

#include "catalog/catalog.hpp"
#include "catalog_test_util.hpp"

using namespace dss;
using namespace dss::catalog;
using namespace dss::catalog::testing;

namespace {

struct SourceStar {
  long long ra_mas, dec_mas;             // RA to 0.01 s of time, Dec to 0.1″, as integer mas
  long long pmra_01, pmdec_01, plx_01;   // 0.1 mas(/yr)
  long long v_001;                        // 0.01 mag
};

long long scaled(const std::string& field, double scale) { return std::llround(std::stod(field) * scale); }

SourceStar parse_line(const std::string& l) {
  SourceStar s{};
  const long long ra_cs = std::stoll(l.substr(0, 2)) * 360000 + std::stoll(l.substr(2, 2)) * 6000 +
                          scaled(l.substr(4, 5), 100.0);
  s.ra_mas = (ra_cs * 150) % 1296000000LL;
  const long long dec_ds = std::stoll(l.substr(11, 2)) * 36000 + std::stoll(l.substr(13, 2)) * 600 +
                           scaled(l.substr(15, 4), 10.0);
  s.dec_mas = (l[10] == '-' ? -dec_ds : dec_ds) * 100;
  s.pmra_01 = scaled(l.substr(20, 9), 10.0);
  s.pmdec_01 = scaled(l.substr(29, 9), 10.0);
  s.plx_01 = scaled(l.substr(38, 7), 10.0);
  s.v_001 = scaled(l.substr(46, 5), 100.0);
  return s;
}

bool same(const CatalogEntry& e, const SourceStar& s) {
  const auto mas = [](double rad) { return std::llround(rad * kMasPerRad); };
  const auto tenth_mas = [](double rad) { return std::llround(rad * kMasPerRad * 10.0); };
  return mas(e.ra_rad) == s.ra_mas && mas(e.dec_rad) == s.dec_mas && tenth_mas(e.pmra_rad_per_yr) == s.pmra_01 &&
         tenth_mas(e.pmdec_rad_per_yr) == s.pmdec_01 && tenth_mas(e.parallax_rad) == s.plx_01 &&
         std::lround(e.v_mag * 100.0f) == s.v_001;
}

}  // namespace

TEST(CatalogSource, EveryStarOfTheSourceIsInTheTableToTheLastDigit) {
  std::ifstream in(DSS_STARS_DAT);
  ASSERT_TRUE(in) << DSS_STARS_DAT;
  std::string line;
  std::size_t stars = 0, large_motion = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const SourceStar s = parse_line(line);
    const std::uint32_t zone = std::min<std::uint32_t>(17999u, static_cast<std::uint32_t>((s.dec_mas + 324000000LL) / 36000));
    const auto ra_cell = static_cast<std::uint32_t>(s.ra_mas / 36000);
    bool found = false;
    for (std::uint32_t rank = 0; rank < 4 && !found; ++rank) {
      CatalogEntry e{};
      found = find_by_id(make_id(zone, ra_cell, rank), e) && same(e, s);
    }
    ASSERT_TRUE(found) << "stars.dat line not in the table exactly: " << line;
    ++stars;
    if (std::llabs(s.pmra_01) >= 4096 || std::llabs(s.pmdec_01) >= 4096 || s.plx_01 >= 1024) ++large_motion;
  }
  EXPECT_EQ(stars, size());
  EXPECT_GT(large_motion, 500u);  // the exception path is exercised (Sirius, 61 Cyg, ...)
}
