#pragma once
// A compact barycentric ephemeris of the Earth for aberration, parallax and light
// deflection: the Earth-Moon barycentre on a Keplerian orbit with secularly varying mean
// elements, the Earth's offset from it (main lunar terms), and the Sun's reflex motion about
// the solar-system barycentre from Jupiter, Saturn, Uranus and Neptune. Velocity good to
// <= 0.02 % of |v| (<= 6 m/s, i.e. <= 4 mas of aberration) over 1900-2100 (tested against
// ERFA's eraEpv00).
#include "astro/time_scales.hpp"
#include "core/types.hpp"

namespace dss::astro {

inline constexpr double kAuM = 149597870700.0;
inline constexpr double kSpeedOfLightMPerS = 299792458.0;
// Schwarzschild radius of the Sun in au (2 G M_sun / c^2).
inline constexpr double kSunSchwarzschildRadiusAu = 1.97412574336e-8;

struct EarthState {
  Vec3 pos_bary_au = Vec3::Zero();          // BCRS (ICRS axes) position of the geocentre
  Vec3 vel_bary_au_per_day = Vec3::Zero();  // and its velocity
  Vec3 pos_helio_au = Vec3::Zero();         // geocentre relative to the Sun
};

// At TDB (TT is fine: the difference is below 2 ms).
EarthState earth_state(const JulianDate& tdb);

}  // namespace dss::astro
