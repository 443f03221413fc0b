// The Moon: the IAU/WGCCRE rotation model with the arguments E1...E13 (NAIF pck00011 BODY301,
// "IAU_MOON"), the 1737.4 km sphere, and its centre as the Earth-Moon barycentre's orbit plus
// the main terms of the lunar theory (astro/earth_ephemeris.hpp). docs/bodies.md.
#include <cmath>

#include "astro/body.hpp"

namespace dss::astro {

namespace {

// E1...E13: phase (deg) and rate (deg per day of TDB).
struct Argument {
  double phase_deg, rate_deg_per_day;
};
constexpr Argument kE[13] = {
    {125.045, -0.0529921}, {250.089, -0.1059842}, {260.008, 13.0120009}, {176.625, 13.3407154},
    {357.529, 0.9856003},  {311.589, 26.4057084}, {134.963, 13.0649930}, {276.617, 0.3287146},
    {34.226, 1.7484877},   {15.134, -0.1589763},  {119.743, 0.0036096},  {239.961, 0.1643573},
    {25.053, 12.9590088}};
// Amplitudes (deg) of sin E_k in alpha0, cos E_k in delta0, sin E_k in W.
constexpr double kRaAmp[13] = {-3.8787, -0.1204, 0.0700, -0.0172, 0.0, 0.0072, 0.0,
                               0.0,     0.0,     -0.0052, 0.0,    0.0, 0.0043};
constexpr double kDecAmp[13] = {1.5419, 0.0239, -0.0278, 0.0068, 0.0, -0.0029, 0.0009,
                                0.0,    0.0,    0.0008,  0.0,    0.0, -0.0009};
constexpr double kWAmp[13] = {3.5610,  0.1208,  -0.0642, 0.0158, 0.0252, -0.0066, -0.0047,
                              -0.0046, 0.0028,  0.0052,  0.0040, 0.0019, -0.0044};
constexpr double kWRateDegPerDay = 13.17635815;

PoleAngles moon_pole(const JulianDate& tdb) {
  const double d = tdb.days_since_j2000(), t = d / kDaysPerJulianCentury;
  double ra = 269.9949 + 0.0031 * t, dec = 66.5392 + 0.0130 * t;
  double w = std::fmod(38.3213 + std::fmod(kWRateDegPerDay * d, 360.0) - 1.4e-12 * d * d, 360.0);
  for (int k = 0; k < 13; ++k) {
    const double e = std::fmod(kE[k].phase_deg + kE[k].rate_deg_per_day * d, 360.0) * kRadPerDeg;
    const double s = std::sin(e);
    ra += kRaAmp[k] * s;
    dec += kDecAmp[k] * std::cos(e);
    w += kWAmp[k] * s;
  }
  return PoleAngles{ra * kRadPerDeg, dec * kRadPerDeg, w * kRadPerDeg};
}

BodyState moon_state(const JulianDate& tdb) {
  const double t = tdb.centuries_since_j2000();
  Vec3 emb_p, emb_v, moon_p, moon_v, sun_p, sun_v;
  emb_heliocentric(t, emb_p, emb_v);
  moon_geocentric(t, moon_p, moon_v);
  sun_barycentric(t, sun_p, sun_v);
  // The Moon's share of the Earth-Moon vector, from the barycentre.
  const double f = kEarthMoonMassRatio / (1.0 + kEarthMoonMassRatio);
  const Vec3 p = emb_p + f * moon_p, v = emb_v + f * moon_v;
  BodyState s;
  s.pos_helio_au = ecliptic_to_equatorial(p);
  s.pos_bary_au = ecliptic_to_equatorial(p + sun_p);
  s.vel_bary_au_per_day = ecliptic_to_equatorial(v + sun_v);
  return s;
}

constexpr double kMoonRadiusM = 1737400.0;

}  // namespace

constinit const Body kMoonBody{BodyId::kMoon,
                     "moon",
                     Ellipsoid{kMoonRadiusM, 0.0},
                     kWRateDegPerDay * kRadPerDeg / kSecondsPerDay,
                     AtmosphereKind::kNone,
                     true,
                     &moon_pole,
                     &moon_state};

}  // namespace dss::astro
