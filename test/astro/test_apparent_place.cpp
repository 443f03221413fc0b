#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "astro/apparent_place.hpp"
#include "core/frames.hpp"
#include "core/geodesy.hpp"
#include "erfa_helpers.hpp"

using namespace dss;
using namespace dss::astro;

namespace {
constexpr double kMas = kRadPerArcsec * 1e-3;

std::int64_t random_t_us(std::mt19937_64& rng) {
  std::uniform_int_distribution<std::int64_t> t(631152000LL * 1000000, 2208988800LL * 1000000);
  return t(rng);
}
}  // namespace

TEST(EarthEphemeris, VelocityWithin002PercentOfEpv00) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> jd(2415020.5, 2488070.5);  // 1900-2100
  double worst_v = 0.0, worst_p = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double d = jd(rng);
    const EarthState s = earth_state(JulianDate{std::floor(d), d - std::floor(d)});
    double pvh[2][3], pvb[2][3];
    eraEpv00(std::floor(d), d - std::floor(d), pvh, pvb);
    const Vec3 vb(pvb[1][0], pvb[1][1], pvb[1][2]), pb(pvb[0][0], pvb[0][1], pvb[0][2]);
    const Vec3 ph(pvh[0][0], pvh[0][1], pvh[0][2]);
    worst_v = std::max(worst_v, (s.vel_bary_au_per_day - vb).norm() / vb.norm());
    worst_p = std::max(worst_p, std::max((s.pos_bary_au - pb).norm(), (s.pos_helio_au - ph).norm()));
  }
  std::printf("Earth ephemeris vs eraEpv00 1900-2100: velocity %.2e of |v| (%.2f m/s), "
              "position %.2e au\n", worst_v, worst_v * 29780.0, worst_p);
  EXPECT_LE(worst_v, 2e-4);
  EXPECT_LE(worst_p, 5e-4);
}

TEST(ApparentPlace, AberrationAndDeflectionMatchErfa) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    Vec3 p(n(rng), n(rng), n(rng));
    p.normalize();
    Vec3 v = Vec3(n(rng), n(rng), n(rng)) * 6e-5;
    const double s = 0.98 + 0.04 * std::fabs(n(rng));
    const double bm1 = std::sqrt(1.0 - v.squaredNorm());
    double pe[3] = {p.x(), p.y(), p.z()}, ve[3] = {v.x(), v.y(), v.z()}, out[3];
    eraAb(pe, ve, s, bm1, out);
    EXPECT_LE(test::angle_between(relativistic_aberration(p, v, s, bm1), Vec3(out[0], out[1], out[2])),
              1e-6 * kMas);
    Vec3 e(n(rng), n(rng), n(rng));
    e.normalize();
    double ee[3] = {e.x(), e.y(), e.z()}, ld[3];
    eraLdsun(pe, ee, s, ld);
    EXPECT_LE((sun_deflection(p, e, s) - Vec3(ld[0], ld[1], ld[2])).norm(), 1e-15);
  }
}

// The whole chain against eraAtco13 (airless): space motion, parallax, deflection, annual and
// diurnal aberration, C_FI; compared as directions in the local frame.
TEST(ApparentPlace, ChainMatchesEraAtco13Within10MasUpTo30DegZenith) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    const std::int64_t t = random_t_us(rng);
    const double lat = std::asin(u(rng)), lon = kPi * u(rng), h = 3000.0 * u01(rng);
    const EarthOrientationParams eop{0.8 * u(rng), 0.5 * u(rng) * kRadPerArcsec,
                                     0.5 * u(rng) * kRadPerArcsec, 0, 0};
    double utc1, utc2;
    test::erfa_utc_from_posix_us(t, utc1, utc2);
    ApparentPlace ap;
    ASSERT_EQ(ap.prepare(t, eop, lat, lon, h), Status::kOk);
    const Vec3 up = -gravity_f_from_lat_lon(lat, lon);
    for (int j = 0; j < 5; ++j) {
      // A catalogue star somewhere within 30 deg of the zenith.
      const double az = kPi * u(rng), zd = 30.0 * kRadPerDeg * std::sqrt(u01(rng));
      double rc, dc;
      eraAtoc13("A", az, zd, utc1, utc2, eop.dut1_s, lon, lat, h, eop.xp_rad, eop.yp_rad, 0, 0, 0,
                0.55, &rc, &dc);
      const double pmra = 800.0 * u(rng), pmdec = 800.0 * u(rng), plx = 300.0 * u01(rng);
      const StarPlace star = star_place_from_catalog_units(rc * kDegPerRad, dc * kDegPerRad, pmra,
                                                           pmdec, plx);
      double aob, zob, hob, dob, rob, eo;
      ASSERT_GE(eraAtco13(star.ra_rad, star.dec_rad, star.pmra_rad_per_yr / std::cos(star.dec_rad),
                          star.pmdec_rad_per_yr, plx * 1e-3, 0.0, utc1, utc2, eop.dut1_s, lon, lat,
                          h, eop.xp_rad, eop.yp_rad, 0, 0, 0, 0.55, &aob, &zob, &hob, &dob, &rob,
                          &eo),
                0);  // 1 = "dubious year" (after ERFA's leap-second table)
      const Vec3 ref = test::itrs_from_az_zd(aob, zob, lat, lon);
      const Vec3 mine = ap.star_f(star);
      worst = std::max(worst, test::angle_between(mine, ref));
      ASSERT_LE(std::acos(mine.dot(up)), 31.0 * kRadPerDeg);
    }
  }
  std::printf("apparent place vs eraAtco13 (airless, z <= 30 deg): max %.3f mas\n", worst / kMas);
  EXPECT_LE(worst, 10.0 * kMas);
}

TEST(ApparentPlace, FastAdvanceMatchesFullPrepare) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double dt : {1.0, 60.0, 600.0}) {
    double worst = 0.0;
    for (int k = 0; k < 50; ++k) {
      const std::int64_t t = random_t_us(rng);
      const double lat = std::asin(u(rng)), lon = kPi * u(rng);
      const EarthOrientationParams eop{0.1, 0.3 * kRadPerArcsec, 0.4 * kRadPerArcsec, 0, 0};
      ApparentPlace fast, full;
      ASSERT_EQ(fast.prepare(t, eop, lat, lon, 100.0), Status::kOk);
      fast.advance(dt);
      ASSERT_EQ(full.prepare(t + static_cast<std::int64_t>(dt * 1e6), eop, lat, lon, 100.0),
                Status::kOk);
      const StarPlace s{kPi * u(rng), 0.5 * kPi * u(rng), 1e-6, -2e-6, 1e-7};
      worst = std::max(worst, test::angle_between(fast.star_f(s), full.star_f(s)));
    }
    std::printf("ApparentPlace::advance(%g s) vs prepare: max %.3f mas\n", dt, worst / kMas);
    if (dt <= 60.0) {
      EXPECT_LE(worst, 0.5 * kMas);
    }
    EXPECT_LE(worst, 5.0 * kMas);
  }
}

TEST(ApparentPlace, RejectsBadInputAndKeepsState) {
  ApparentPlace ap;
  ASSERT_EQ(ap.prepare(1622520720250000LL, {}, 0.7, -1.3, 0.0), Status::kOk);
  const Vec3 before = ap.star_f(StarPlace{1.0, 0.2, 0, 0, 0});
  EXPECT_EQ(ap.prepare(1622520720250000LL, {}, NAN, 0.0, 0.0), Status::kInvalidInput);
  EXPECT_EQ(ap.prepare(0, {}, 0.0, 0.0, 0.0), Status::kInvalidInput);  // before 1972
  EXPECT_EQ(ap.star_f(StarPlace{1.0, 0.2, 0, 0, 0}), before);
}
