// Mars: the IAU 2015 rotation model (WGCCRE, Archinal et al. 2018; NAIF pck00011 BODY499 with
// its periodic terms), the IAU 2000 ellipsoid, and a truncated VSOP87 heliocentric orbit plus
// the Sun's barycentric reflex. docs/bodies.md gives the measured accuracy.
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

// Mars about the Sun: VSOP87 (Bretagnon & Francou 1988; heliocentric L, B, R on the J2000
// ecliptic), truncated to the 54 terms whose share of the velocity exceeds 1e-5 of |v| over
// 2000-2050, with amplitude, phase (rad) and frequency (rad per Julian millennium of TDB) in
// single precision: the barycentric velocity stays within 1e-4 of the full series
// (docs/bodies.md) for 648 bytes of table.
struct VsopTerm {
  float amp, phase, freq;
};
constexpr VsopTerm kVsop[] = {
    // L0
    {0.18656368093f, 5.0503710027f, 3340.6124267f}, {6.2034771158f, 0.0f, 0.0f},
    {0.01108216816f, 5.4009983634f, 6681.2248534f}, {0.00091798406f, 5.7547874467f, 10021.83728f},
    {8.715691e-05f, 6.1100515314f, 13362.449707f}, {0.00027744987f, 5.9704951315f, 3.523118349f},
    {7.774872e-05f, 3.3396876138f, 5621.8429232f}, {0.00012315897f, 0.84956094002f, 2810.9214616f},
    {0.00010610235f, 2.9395856034f, 2281.2304965f}, {6.797556e-05f, 0.36462229657f, 398.14900341f},
    {8.91566e-06f, 0.18293837498f, 16703.062133f}, {8.926784e-05f, 4.1569784643f, 0.0172536522f},
    {4.161108e-05f, 0.22814971327f, 2942.4634233f}, {3.575078e-05f, 1.6618650571f, 2544.3144199f},
    {1.528141e-05f, 1.14979302f, 6151.5338883f}, {1.024902e-05f, 3.6933409928f, 8962.4553499f},
    {3.075252e-05f, 0.85696614132f, 191.44826611f}, {2.628117e-05f, 0.64806124465f, 3337.0893084f},
    {2.579844e-05f, 0.02996736156f, 3344.135545f}, {2.937546e-05f, 6.078937114f, 0.0673103028f},
    {2.389414e-05f, 5.0389644266f, 796.29800682f}, {1.264357e-05f, 3.6227512259f, 5092.1519581f},
    {6.35548e-06f, 2.9218222513f, 8432.7643848f}, {1.798806e-05f, 0.65634057445f, 529.69096509f},
    {1.546404e-05f, 2.9157970172f, 1751.5395314f}, {1.286228e-05f, 3.0679606503f, 2146.1654165f},
    // L1
    {3340.612427f, 0.0f, 0.0f}, {0.01457554523f, 3.6043373324f, 3340.6124267f},
    {0.00168414711f, 3.923185678f, 6681.2248534f}, {0.00020622975f, 4.2610884458f, 10021.83728f},
    // B0
    {0.03197134986f, 3.7683204243f, 3340.6124267f}, {0.00298033234f, 4.1061699631f, 6681.2248534f},
    {0.00031365539f, 4.4465105309f, 10021.83728f}, {0.00289104742f, 0.0f, 0.0f},
    {3.4841e-05f, 4.7881254926f, 13362.449707f},
    // B1
    {0.00217310991f, 6.0447219478f, 3340.6124267f}, {0.00012834709f, 1.6081066792f, 6681.2248534f},
    // R0
    {1.5303348827f, 0.0f, 0.0f}, {0.1418495316f, 3.4797128353f, 3340.6124267f},
    {0.00660776362f, 3.8178344302f, 6681.2248534f}, {0.00046179117f, 4.1559531678f, 10021.83728f},
    {3.82516e-05f, 4.4940718369f, 13362.449707f}, {7.485318e-05f, 1.772390784f, 5621.8429232f},
    {8.109733e-05f, 5.5595841632f, 2810.9214616f}, {5.523191e-05f, 1.3643630377f, 2281.2304965f},
    {2.484394e-05f, 4.9254563992f, 2942.4634233f}, {2.306537e-05f, 0.09081579001f, 2544.3144199f},
    {1.999396e-05f, 5.3605961771f, 3337.0893084f}, {1.960195e-05f, 4.7424943764f, 3344.135545f},
    {9.92252e-06f, 5.8386196195f, 6151.5338883f}, {1.167119e-05f, 2.1126086834f, 5092.1519581f},
    // R1
    {0.01107433345f, 2.0325052486f, 3340.6124267f}, {0.00103175887f, 2.3707184781f, 6681.2248534f},
    {0.0001081588f, 2.7088809566f, 10021.83728f},
};
// Terms per power of T for L, B, R (in kVsop's order).
constexpr int kVsopCounts[3][3] = {{26, 4, 0}, {5, 2, 0}, {14, 3, 0}};

// One variable: value and derivative (per millennium) at T millennia; `next` walks kVsop.
void vsop_variable(const int (&counts)[3], double t, int& next, double& v, double& dv) {
  v = dv = 0.0;
  double t_pow = 1.0, t_pow_minus_1 = 0.0;
  for (int power = 0; power < 3; ++power) {
    double c = 0.0, s = 0.0;
    for (int k = 0; k < counts[power]; ++k, ++next) {
      const VsopTerm& x = kVsop[next];
      const double arg = static_cast<double>(x.phase) + static_cast<double>(x.freq) * t;
      c += static_cast<double>(x.amp) * std::cos(arg);
      s += static_cast<double>(x.amp) * static_cast<double>(x.freq) * std::sin(arg);
    }
    v += t_pow * c;
    dv += power * t_pow_minus_1 * c - t_pow * s;
    t_pow_minus_1 = t_pow;
    t_pow *= t;
  }
}

// Heliocentric ecliptic position (au) and velocity (au/day).
void mars_heliocentric(double t_cy, Vec3& pos, Vec3& vel) {
  constexpr double kDaysPerMillennium = 365250.0;
  const double t = t_cy / 10.0;
  double lbr[3], dlbr[3];
  int next = 0;
  for (int i = 0; i < 3; ++i) {
    vsop_variable(kVsopCounts[i], t, next, lbr[i], dlbr[i]);
    dlbr[i] /= kDaysPerMillennium;
  }
  const double cl = std::cos(lbr[0]), sl = std::sin(lbr[0]), cb = std::cos(lbr[1]), sb = std::sin(lbr[1]);
  const Vec3 u(cb * cl, cb * sl, sb);
  pos = lbr[2] * u;
  vel = dlbr[2] * u + lbr[2] * Vec3(-sb * cl * dlbr[1] - cb * sl * dlbr[0],
                                    -sb * sl * dlbr[1] + cb * cl * dlbr[0], cb * dlbr[1]);
}

BodyState mars_state(const JulianDate& tdb) {
  const double t = tdb.centuries_since_j2000();
  Vec3 p, v, sun_p, sun_v;
  mars_heliocentric(t, p, v);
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
