#include "sim/catalog_sky.hpp"

#include <cmath>
#include <utility>

#include "catalog/catalog.hpp"

namespace dss::sim {

StarListSky make_catalog_sky(double mag_limit, double years) {
  std::vector<SkyStar> stars;
  stars.reserve(catalog::size());
  catalog::CatalogEntry e{};
  for (std::size_t i = 0; i < catalog::size(); ++i) {
    if (!catalog::entry_at(i, e) || static_cast<double>(e.v_mag) > mag_limit) continue;
    const double dec = e.dec_rad + e.pmdec_rad_per_yr * years;
    const double ra = e.ra_rad + e.pmra_rad_per_yr * years / std::fmax(1e-9, std::cos(e.dec_rad));
    stars.push_back(SkyStar{e.id,
                            Vec3(std::cos(dec) * std::cos(ra), std::cos(dec) * std::sin(ra),
                                 std::sin(dec)),
                            static_cast<double>(e.v_mag)});
  }
  return StarListSky(std::move(stars));
}

}  // namespace dss::sim
