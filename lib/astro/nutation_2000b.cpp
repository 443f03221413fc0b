// IAU 2000B nutation (McCarthy & Luzum 2003): the 77 largest luni-solar terms of IAU 2000A
// with simplified (linear) arguments, and fixed offsets in place of the planetary terms.
#include <cmath>

#include "astro/earth_orientation.hpp"
#include "astro/nutation_terms.hpp"

namespace dss::astro {

namespace {
constexpr LuniSolarTerm kTerms[] = {
#include "astro/tables/nutation_2000b_terms.inc"
};
constexpr double kTurnArcsec = 1296000.0;
constexpr double kUnitRad = kRadPerArcsec * 1e-7;  // 0.1 uas
constexpr double kPlanetaryDpsiRad = -0.135e-3 * kRadPerArcsec;
constexpr double kPlanetaryDepsRad = 0.388e-3 * kRadPerArcsec;
}  // namespace

void nutation_iau2000b(const JulianDate& tt, double& dpsi_rad, double& deps_rad) {
  const double t = tt.centuries_since_j2000();
  const double el = std::fmod(485868.249036 + 1717915923.2178 * t, kTurnArcsec) * kRadPerArcsec;
  const double elp = std::fmod(1287104.79305 + 129596581.0481 * t, kTurnArcsec) * kRadPerArcsec;
  const double f = std::fmod(335779.526232 + 1739527262.8478 * t, kTurnArcsec) * kRadPerArcsec;
  const double d = std::fmod(1072260.70369 + 1602961601.2090 * t, kTurnArcsec) * kRadPerArcsec;
  const double om = std::fmod(450160.398036 - 6962890.5431 * t, kTurnArcsec) * kRadPerArcsec;
  double dp = 0.0, de = 0.0;
  sum_luni_solar(kTerms, el, elp, f, d, om, t, dp, de);
  dpsi_rad = dp * kUnitRad + kPlanetaryDpsiRad;
  deps_rad = de * kUnitRad + kPlanetaryDepsRad;
}

}  // namespace dss::astro
