// Mars: the IAU 2015 rotation model (WGCCRE, Archinal et al. 2018; NAIF pck00011 BODY499 with
// its periodic terms), the IAU 2000 ellipsoid, and a Keplerian heliocentric orbit (Standish)
// plus the Sun's barycentric reflex. docs/bodies.md gives the measured accuracy.
#include <cmath>

#include "astro/body.hpp"

namespace dss::astro {

namespace {

// One periodic term of alpha0 (sine), delta0 (cosine) or W (sine): amplitude (deg), argument
// phase (deg) and rate (deg per Julian century of TDB).
struct PeriodicTerm {
  double amp_deg, phase_deg, rate_deg_per_cy;
};
constexpr PeriodicTerm kRaTerms[] = {
    {0.000068, 198.991226, 19139.4819985}, {0.000238, 226.292679, 38280.8511281},
    {0.000052, 249.663391, 57420.7251593}, {0.000009, 266.183510, 76560.6367950},
    {0.419057, 79.398797, 0.5042615}};
constexpr PeriodicTerm kDecTerms[] = {
    {0.000051, 122.433576, 19139.9407476}, {0.000141, 43.058401, 38280.8753272},
    {0.000031, 57.663379, 57420.7517205},  {0.000005, 79.476401, 76560.6495004},
    {1.591274, 166.325722, 0.5042615}};
constexpr PeriodicTerm kWTerms[] = {
    {0.000145, 129.071773, 19140.0328244}, {0.000157, 36.352167, 38281.0473591},
    {0.000040, 56.668646, 57420.9295360},  {0.000001, 67.364003, 76560.2552215},
    {0.000001, 104.792680, 95700.4387578}, {0.584542, 95.391654, 0.5042615}};
constexpr double kWRateDegPerDay = 350.891982443297;

template <std::size_t N>
double series_deg(const PeriodicTerm (&terms)[N], double t_cy, bool cosine) {
  double sum = 0.0;
  for (const PeriodicTerm& p : terms) {
    const double arg = (p.phase_deg + p.rate_deg_per_cy * t_cy) * kRadPerDeg;
    sum += p.amp_deg * (cosine ? std::cos(arg) : std::sin(arg));
  }
  return sum;
}

PoleAngles mars_pole(const JulianDate& tdb) {
  const double d = tdb.days_since_j2000(), t = d / kDaysPerJulianCentury;
  PoleAngles p;
  p.ra_rad = (317.269202 - 0.10927547 * t + series_deg(kRaTerms, t, false)) * kRadPerDeg;
  p.dec_rad = (54.432516 - 0.05827105 * t + series_deg(kDecTerms, t, true)) * kRadPerDeg;
  // The whole turns removed first: W grows by 350.9 deg a day.
  const double w_deg = std::fmod(176.049863 + std::fmod(kWRateDegPerDay * d, 360.0), 360.0);
  p.w_rad = (w_deg + series_deg(kWTerms, t, false)) * kRadPerDeg;
  return p;
}

// Standish's mean elements for Mars, 1800-2050.
constexpr KeplerElements kMarsElements{1.52371034,  0.00001847,  0.09339410,   0.00007882,
                                       1.84969142,  -0.00813131, -4.55343205,  19140.30268499,
                                       -23.94362959, 0.44441088, 49.55953891,  -0.29257343};

BodyState mars_state(const JulianDate& tdb) {
  const double t = tdb.centuries_since_j2000();
  Vec3 p, v, sun_p, sun_v;
  kepler(kMarsElements, t, p, v);
  sun_barycentric(t, sun_p, sun_v);
  BodyState s;
  s.pos_helio_au = ecliptic_to_equatorial(p);
  s.pos_bary_au = ecliptic_to_equatorial(p + sun_p);
  s.vel_bary_au_per_day = ecliptic_to_equatorial(v + sun_v);
  return s;
}

// IAU 2000 ellipsoid (a = 3396.19 km, b = 3376.20 km).
constexpr double kMarsA = 3396190.0, kMarsB = 3376200.0;

}  // namespace

constinit const Body kMarsBody{BodyId::kMars,
                     "mars",
                     Ellipsoid{kMarsA, (kMarsA - kMarsB) / kMarsA},
                     kWRateDegPerDay * kRadPerDeg / kSecondsPerDay,
                     AtmosphereKind::kCarbonDioxide,
                     true,
                     &mars_pole,
                     &mars_state};

}  // namespace dss::astro
