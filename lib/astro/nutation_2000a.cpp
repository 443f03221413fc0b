// IAU 2000A nutation (Mathews, Herring & Buffett 2002; IERS Conventions 2010 Tables 5.3a/b):
// 678 luni-solar and 687 planetary terms. Host only: built into dss_astro_iau2000a.
#include <cmath>

#include "astro/earth_orientation.hpp"
#include "astro/fundamental_arguments.hpp"
#include "astro/nutation_terms.hpp"

namespace dss::astro {

namespace {
constexpr LuniSolarTerm kLuniSolar[] = {
#include "astro/tables/nutation_2000a_ls_terms.inc"
};
constexpr PlanetaryTerm kPlanetary[] = {
#include "astro/tables/nutation_2000a_pl_terms.inc"
};
constexpr double kTurnArcsec = 1296000.0;
constexpr double kUnitRad = kRadPerArcsec * 1e-7;
}  // namespace

void nutation_iau2000a(const JulianDate& tt, double& dpsi_rad, double& deps_rad) {
  const double t = tt.centuries_since_j2000();
  // Luni-solar: IERS 2003 arguments, with the MHB2000 values for l' and D.
  const double el = fa::mean_anomaly_moon(t);
  const double elp = std::fmod(1287104.79305 + t * (129596581.0481 + t * (-0.5532 + t * (0.000136 + t * (-0.00001149)))),
                               kTurnArcsec) * kRadPerArcsec;
  const double f = fa::mean_argument_latitude_moon(t);
  const double d = std::fmod(1072260.70369 + t * (1602961601.2090 + t * (-6.3706 + t * (0.006593 + t * (-0.00003169)))),
                             kTurnArcsec) * kRadPerArcsec;
  const double om = fa::mean_longitude_node_moon(t);
  double dp = 0.0, de = 0.0;
  sum_luni_solar(kLuniSolar, el, elp, f, d, om, t, dp, de);
  const double dpsi_ls = dp * kUnitRad, deps_ls = de * kUnitRad;

  // Planetary: MHB2000 linear lunar arguments, IERS 2003 planetary longitudes.
  const double al = std::fmod(2.35555598 + 8328.6914269554 * t, kTwoPi);
  const double af = std::fmod(1.627905234 + 8433.466158131 * t, kTwoPi);
  const double ad = std::fmod(5.198466741 + 7771.3771468121 * t, kTwoPi);
  const double aom = std::fmod(2.18243920 - 33.757045 * t, kTwoPi);
  const double apa = fa::general_precession_longitude(t);
  const double alme = fa::mean_longitude_mercury(t);
  const double alve = fa::mean_longitude_venus(t);
  const double alea = fa::mean_longitude_earth(t);
  const double alma = fa::mean_longitude_mars(t);
  const double alju = fa::mean_longitude_jupiter(t);
  const double alsa = fa::mean_longitude_saturn(t);
  const double alur = fa::mean_longitude_uranus(t);
  const double alne = std::fmod(5.321159000 + 3.8127774000 * t, kTwoPi);
  dp = 0.0;
  de = 0.0;
  for (std::size_t i = std::size(kPlanetary); i-- > 0;) {
    const PlanetaryTerm& x = kPlanetary[i];
    const double arg = std::fmod(x.nl * al + x.nf * af + x.nd * ad + x.nom * aom + x.nme * alme +
                                     x.nve * alve + x.nea * alea + x.nma * alma + x.nju * alju +
                                     x.nsa * alsa + x.nur * alur + x.nne * alne + x.npa * apa,
                                 kTwoPi);
    const double s = std::sin(arg), c = std::cos(arg);
    dp += x.sp * s + x.cp * c;
    de += x.se * s + x.ce * c;
  }
  dpsi_rad = dpsi_ls + dp * kUnitRad;
  deps_rad = deps_ls + de * kUnitRad;
}

}  // namespace dss::astro
