#include "astro/earth_ephemeris.hpp"

#include <cmath>

namespace dss::astro {

namespace {

using Elements = KeplerElements;
constexpr Elements kEmb{1.00000261, 0.00000562, 0.01671123, -0.00004392, -0.00001531, -0.01294668,
                        100.46457166, 35999.37244981, 102.93768193, 0.32327364, 0.0, 0.0};
struct Perturber {
  Elements el;
  double mass_ratio;  // body mass / solar mass
};
constexpr Perturber kPerturbers[] = {
    {{0.72333566, 0.00000390, 0.00677672, -0.00004107, 3.39467605, -0.00078890, 181.97909950,
      58517.81538729, 131.60246718, 0.00268329, 76.67984255, -0.27769418},
     1.0 / 408523.71},
    {kEmb, 1.0 / 328900.56},
    {{5.20288700, -0.00011607, 0.04838624, -0.00013253, 1.30439695, -0.00183714, 34.39644051,
      3034.74612775, 14.72847983, 0.21252668, 100.47390909, 0.20469106},
     1.0 / 1047.3486},
    {{9.53667594, -0.00125060, 0.05386179, -0.00050991, 2.48599187, 0.00193609, 49.95424423,
      1222.49362201, 92.59887831, -0.41897216, 113.66242448, -0.28867794},
     1.0 / 3497.898},
    {{19.18916464, -0.00196176, 0.04725744, -0.00004397, 0.77263783, -0.00242939, 313.23810451,
      428.48202785, 170.95427630, 0.40805281, 74.01692503, 0.04240589},
     1.0 / 22902.98},
    {{30.06992276, 0.00026291, 0.00859048, 0.00005105, 1.77004347, 0.00035372, -55.12002969,
      218.45945325, 44.96476227, -0.32241464, 131.78422574, -0.00508664},
     1.0 / 19412.24},
};

}  // namespace

void kepler(const KeplerElements& el, double t, Vec3& pos, Vec3& vel) {
  const double a = el.a + el.a_dot * t;
  const double e = el.e + el.e_dot * t;
  const double inc = (el.i + el.i_dot * t) * kRadPerDeg;
  const double l = (el.l + el.l_dot * t) * kRadPerDeg;
  const double w = (el.w + el.w_dot * t) * kRadPerDeg;
  const double node = (el.node + el.node_dot * t) * kRadPerDeg;
  const double n = el.l_dot * kRadPerDeg / kDaysPerJulianCentury;  // rad/day
  const double m = std::remainder(l - w, kTwoPi);
  double ea = m + e * std::sin(m);
  for (int k = 0; k < 5; ++k) ea -= (ea - e * std::sin(ea) - m) / (1.0 - e * std::cos(ea));
  const double ce = std::cos(ea), se = std::sin(ea), b = std::sqrt(1.0 - e * e);
  const double xp = a * (ce - e), yp = a * b * se;
  const double ea_dot = n / (1.0 - e * ce);
  const double vxp = -a * se * ea_dot, vyp = a * b * ce * ea_dot;
  const double om = w - node;
  const double co = std::cos(om), so = std::sin(om), cn = std::cos(node), sn = std::sin(node);
  const double ci = std::cos(inc), si = std::sin(inc);
  const Vec3 px(cn * co - sn * so * ci, sn * co + cn * so * ci, so * si);
  const Vec3 py(-cn * so - sn * co * ci, -sn * so + cn * co * ci, co * si);
  pos = xp * px + yp * py;
  vel = vxp * px + vyp * py;
}

namespace {

// Geocentric Moon (ecliptic, J2000 equinox), au and au/day: the main terms of the ELP theory
// (Meeus, Astronomical Algorithms ch. 47). Only its 1/82.3 share moves the Earth.
struct MoonTerm {
  double amp;
  int d, m, mp, f;
};
constexpr MoonTerm kMoonLon[] = {  // degrees, sine
    {6.288774, 0, 0, 1, 0},  {1.274027, 2, 0, -1, 0}, {0.658314, 2, 0, 0, 0},
    {0.213618, 0, 0, 2, 0},  {-0.185116, 0, 1, 0, 0}, {-0.114332, 0, 0, 0, 2},
    {0.058793, 2, 0, -2, 0}, {0.057066, 2, -1, -1, 0}, {0.053322, 2, 0, 1, 0},
    {0.045758, 2, -1, 0, 0}};
constexpr MoonTerm kMoonDist[] = {  // km, cosine
    {-20905.355, 0, 0, 1, 0}, {-3699.111, 2, 0, -1, 0}, {-2955.968, 2, 0, 0, 0},
    {-569.925, 0, 0, 2, 0},   {48.888, 0, 1, 0, 0},     {-3.149, 0, 0, 0, 2},
    {246.158, 2, 0, -2, 0},   {-152.138, 2, -1, -1, 0}, {-170.733, 2, 0, 1, 0},
    {-204.586, 2, -1, 0, 0}};
constexpr MoonTerm kMoonLat[] = {  // degrees, sine
    {5.128122, 0, 0, 0, 1}, {0.280602, 0, 0, 1, 1}, {0.277693, 0, 0, 1, -1},
    {0.173237, 2, 0, 0, -1}};

}  // namespace

void moon_geocentric(double t, Vec3& pos, Vec3& vel) {
  constexpr double kPerDay = kRadPerDeg / kDaysPerJulianCentury;
  const double lp_rate = 481267.88123421, d_rate = 445267.1114034, m_rate = 35999.0502909,
               mp_rate = 477198.8675055, f_rate = 483202.0175233;
  const double lp = (218.3164477 + lp_rate * t) * kRadPerDeg;
  const double d = (297.8501921 + d_rate * t) * kRadPerDeg;
  const double m = (357.5291092 + m_rate * t) * kRadPerDeg;
  const double mp = (134.9633964 + mp_rate * t) * kRadPerDeg;
  const double f = (93.2720950 + f_rate * t) * kRadPerDeg;
  auto sum = [&](const auto& terms, bool sine, double& v, double& dv) {
    v = 0.0;
    dv = 0.0;
    for (const MoonTerm& x : terms) {
      const double arg = x.d * d + x.m * m + x.mp * mp + x.f * f;
      const double rate = (x.d * d_rate + x.m * m_rate + x.mp * mp_rate + x.f * f_rate) * kPerDay;
      if (sine) {
        v += x.amp * std::sin(arg);
        dv += x.amp * std::cos(arg) * rate;
      } else {
        v += x.amp * std::cos(arg);
        dv -= x.amp * std::sin(arg) * rate;
      }
    }
  };
  double dl, ddl, b, db, r, dr;
  sum(kMoonLon, true, dl, ddl);
  sum(kMoonLat, true, b, db);
  sum(kMoonDist, false, r, dr);
  // Of date -> J2000 equinox: remove the general precession in longitude.
  constexpr double kPrecArcsecPerCy = 5029.0966;
  const double lon = lp + dl * kRadPerDeg - kPrecArcsecPerCy * t * kRadPerArcsec;
  const double dlon = lp_rate * kPerDay + ddl * kRadPerDeg -
                      kPrecArcsecPerCy * kRadPerArcsec / kDaysPerJulianCentury;
  const double lat = b * kRadPerDeg, dlat = db * kRadPerDeg;
  const double dist = (385000.56 + r) * 1000.0 / kAuM, ddist = dr * 1000.0 / kAuM;
  const double cl = std::cos(lon), sl = std::sin(lon), cb = std::cos(lat), sb = std::sin(lat);
  const Vec3 u(cb * cl, cb * sl, sb);
  pos = dist * u;
  vel = ddist * u + dist * Vec3(-sb * cl * dlat - cb * sl * dlon, -sb * sl * dlat + cb * cl * dlon,
                                cb * dlat);
}

namespace {
constexpr double kObliquityJ2000Rad = 84381.406 * kRadPerArcsec;
}  // namespace

Vec3 ecliptic_to_equatorial(const Vec3& v) {
  const double c = std::cos(kObliquityJ2000Rad), s = std::sin(kObliquityJ2000Rad);
  return Vec3(v.x(), c * v.y() - s * v.z(), s * v.y() + c * v.z());
}

void emb_heliocentric(double t, Vec3& pos, Vec3& vel) { kepler(kEmb, t, pos, vel); }

void sun_barycentric(double t, Vec3& sun_p, Vec3& sun_v) {
  // The Sun about the barycentre: minus the mass-weighted heliocentric planets.
  double mass_sum = 1.0;
  for (const Perturber& p : kPerturbers) mass_sum += p.mass_ratio;
  sun_p = Vec3::Zero();
  sun_v = Vec3::Zero();
  for (const Perturber& p : kPerturbers) {
    Vec3 pp, pv;
    kepler(p.el, t, pp, pv);
    sun_p -= (p.mass_ratio / mass_sum) * pp;
    sun_v -= (p.mass_ratio / mass_sum) * pv;
  }
}

EarthState earth_state(const JulianDate& tdb) {
  const double t = tdb.centuries_since_j2000();
  Vec3 emb_p, emb_v, moon_p, moon_v;
  kepler(kEmb, t, emb_p, emb_v);
  moon_geocentric(t, moon_p, moon_v);
  const double f = 1.0 / (1.0 + kEarthMoonMassRatio);
  const Vec3 earth_p = emb_p - f * moon_p;
  const Vec3 earth_v = emb_v - f * moon_v;
  Vec3 sun_p, sun_v;
  sun_barycentric(t, sun_p, sun_v);
  EarthState s;
  s.pos_helio_au = ecliptic_to_equatorial(earth_p);
  s.pos_bary_au = ecliptic_to_equatorial(earth_p + sun_p);
  s.vel_bary_au_per_day = ecliptic_to_equatorial(earth_v + sun_v);
  return s;
}

}  // namespace dss::astro
