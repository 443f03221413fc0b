#pragma once
// The star catalog as a sky source for the Monte Carlo: every star of the linked host catalog
// (V <= 9), at its J2000 position moved linearly by its proper motion to the given epoch, as a
// brightness-sorted StarListSky. Host only (links dss_catalog_host).
#include "sim/sky_source.hpp"

namespace dss::sim {

StarListSky make_catalog_sky(double mag_limit, double years_since_j2000 = 0.0);

}  // namespace dss::sim
