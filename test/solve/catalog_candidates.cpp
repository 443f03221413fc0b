#include "catalog_candidates.hpp"

#include <cmath>

#include "catalog/catalog.hpp"
#include "core/types.hpp"

namespace dss::test {

std::vector<CandidateStar> catalog_stars_near(double ra_deg, double dec_deg) {
  std::vector<CandidateStar> out;
  const double ra0 = ra_deg * kRadPerDeg, dec0 = dec_deg * kRadPerDeg;
  const Vec3 b(std::cos(ra0) * std::cos(dec0), std::sin(ra0) * std::cos(dec0), std::sin(dec0));
  catalog::CatalogEntry e;
  for (std::size_t i = 0; catalog::entry_at(i, e); ++i) {
    const Vec3 u(std::cos(e.ra_rad) * std::cos(e.dec_rad), std::sin(e.ra_rad) * std::cos(e.dec_rad),
                 std::sin(e.dec_rad));
    if (u.dot(b) < std::cos(14.0 * kRadPerDeg)) continue;
    constexpr double kMas = kRadPerArcsec * 1e-3;
    out.push_back({e.id, e.ra_rad * kDegPerRad, e.dec_rad * kDegPerRad, e.pmra_rad_per_yr / kMas,
                   e.pmdec_rad_per_yr / kMas, e.parallax_rad / kMas, e.v_mag});
  }
  return out;
}

}  // namespace dss::test
