#pragma once
// Mars time of a fix (Allison & McEwen 2000, the Mars24 algorithm): the Mars Sol Date and the
// local mean solar time at an east longitude. docs/bodies.md.
#include "astro/time_scales.hpp"

namespace dss::astro {

struct MarsTime {
  double msd = 0.0;     // Mars Sol Date (sols)
  double mtc_h = 0.0;   // Coordinated Mars Time: mean solar time at the prime meridian, [0, 24)
  double lmst_h = 0.0;  // local mean solar time at the longitude, [0, 24)
};

// At TT; lon_east_rad is the planetocentric east longitude.
MarsTime mars_time(const JulianDate& tt, double lon_east_rad);

}  // namespace dss::astro
