#pragma once
// The built-in catalog's stars near a direction, as candidates for the ERFA log generator.
#include <vector>

#include "erfa_log_generator.hpp"

namespace dss::test {

// Catalog stars within 14 deg of the direction (ICRS ra, dec in deg).
std::vector<CandidateStar> catalog_stars_near(double ra_deg, double dec_deg);

}  // namespace dss::test
