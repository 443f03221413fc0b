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

// The pieces, for the other bodies (docs/bodies.md). t: Julian centuries of TDB since J2000.0;
// ecliptic functions give J2000 ecliptic and equinox, au and au/day.

// Mean Keplerian elements referred to the J2000 ecliptic and equinox, with their rates per
// Julian century (Standish, "Keplerian elements for approximate positions of the major
// planets", JPL, valid 1800-2050): a (au), e, I, L, longitude of perihelion, node (deg).
struct KeplerElements {
  double a, a_dot, e, e_dot, i, i_dot, l, l_dot, w, w_dot, node, node_dot;
};
// Heliocentric ecliptic position and velocity on the osculating-mean ellipse.
void kepler(const KeplerElements& el, double t, Vec3& pos, Vec3& vel);
// The Earth-Moon barycentre about the Sun.
void emb_heliocentric(double t, Vec3& pos, Vec3& vel);
// The Sun about the solar-system barycentre (reflex of Venus to Neptune).
void sun_barycentric(double t, Vec3& pos, Vec3& vel);
// The geocentric Moon: the main terms of the ELP theory (Meeus, Astronomical Algorithms ch. 47).
void moon_geocentric(double t, Vec3& pos, Vec3& vel);
// J2000 ecliptic -> ICRS axes (the J2000 obliquity; the frame bias is far below these series).
Vec3 ecliptic_to_equatorial(const Vec3& v);

inline constexpr double kEarthMoonMassRatio = 81.30056;

}  // namespace dss::astro
