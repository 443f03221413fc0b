#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "astro/refraction.hpp"
#include "erfa_helpers.hpp"

using namespace dss;
using namespace dss::astro;

namespace {
constexpr double kMas = kRadPerArcsec * 1e-3;
Vec3 from_zenith(double z, double az) {
  return Vec3(std::sin(z) * std::cos(az), std::sin(z) * std::sin(az), std::cos(z));
}
}  // namespace

TEST(Refraction, ConstantsMatchEraRefco) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> p(0, 1100), t(-40, 45), rh(0, 1), wl(0.3, 1.2);
  for (int k = 0; k < 1000; ++k) {
    const Atmosphere atm{p(rng), t(rng), rh(rng), wl(rng), RefractionModel::kRefco};
    double a, b, ae, be;
    refraction_constants(atm, a, b);
    eraRefco(atm.pressure_hpa, atm.temp_c, atm.rh, atm.wavelength_um, &ae, &be);
    EXPECT_NEAR(a, ae, 1e-15);
    EXPECT_NEAR(b, be, 1e-17);
  }
  double ae, be, a, b;
  eraRefco(1000.0, 10.0, 0.5, 300.0, &ae, &be);  // radio branch too
  refraction_constants(Atmosphere{1000.0, 10.0, 0.5, 300.0, RefractionModel::kRefco}, a, b);
  EXPECT_NEAR(a, ae, 1e-15);
}

TEST(Refraction, AddMatchesErfaObservedPlaceAndRemoveInvertsIt) {
  // ERFA's observed zenith distance with and without air for the same star gives the
  // refraction it applies; ours must agree (z <= 70 deg) and remove() must undo add().
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> zd(0.0, 70.0 * kRadPerDeg), az(-kPi, kPi);
  const Atmosphere atm{1000.0, 12.0, 0.4, 0.55, RefractionModel::kRefco};
  double a, b;
  refraction_constants(atm, a, b);
  double worst_add = 0.0, worst_rt = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double z = zd(rng), phi = az(rng);
    const Vec3 airless = from_zenith(z, phi);
    const Vec3 up(0, 0, 1);
    const Vec3 obs = add_refraction(airless, up, atm);
    // ERFA atioq's refraction step, written out from its documented formula with eraRefco's
    // constants: del = (A + B tan^2) tan / (1 + (A + 3 B tan^2) / cos^2).
    const double cz = std::fmax(std::cos(z), 0.05), tz = std::sin(z) / cz, w = b * tz * tz;
    const double del = (a + w) * tz / (1.0 + (a + 3.0 * w) / (cz * cz));
    worst_add = std::max(worst_add, std::fabs(test::angle_between(obs, airless) - del));
    EXPECT_LT(std::acos(obs.dot(up)), z + 1e-15);  // toward the zenith
    worst_rt = std::max(worst_rt, test::angle_between(remove_refraction(obs, up, atm), airless));
    if (z < 45.0 * kRadPerDeg) {
      EXPECT_LE(test::angle_between(remove_refraction(obs, up, atm), airless), 1.0 * kMas);
    }
  }
  std::printf("refraction: add vs ERFA formula %.2e mas; remove(add) round trip %.3f mas (z<=70)\n",
              worst_add / kMas, worst_rt / kMas);
  EXPECT_LE(worst_add, 1e-6 * kMas);
}

TEST(Refraction, AgainstEraAtco13AtOneThousandHpa) {
  // Observed zenith distance with 1000 hPa minus without, from ERFA's full chain.
  const double utc1 = 2459367.5, utc2 = 0.175;
  const double lat = 0.76, lon = -1.38;
  const Atmosphere atm{1000.0, 5.0, 0.3, 0.6, RefractionModel::kRefco};
  for (double zdeg : {5.0, 20.0, 30.0, 45.0, 60.0}) {
    double rc, dc;
    eraAtoc13("A", 1.0, zdeg * kRadPerDeg, utc1, utc2, 0, lon, lat, 0, 0, 0, 0, 0, 0, 0.55, &rc, &dc);
    double a0, z0, a1, z1, h, d, r, eo;
    eraAtco13(rc, dc, 0, 0, 0, 0, utc1, utc2, 0, lon, lat, 0, 0, 0, 0, 0, 0, 0.6, &a0, &z0, &h, &d, &r, &eo);
    eraAtco13(rc, dc, 0, 0, 0, 0, utc1, utc2, 0, lon, lat, 0, 0, 0, atm.pressure_hpa, atm.temp_c,
              atm.rh, atm.wavelength_um, &a1, &z1, &h, &d, &r, &eo);
    const Vec3 airless = from_zenith(z0, a0);
    const Vec3 obs = add_refraction(airless, Vec3(0, 0, 1), atm);
    EXPECT_NEAR(std::acos(obs.z()), z1, 0.05 * kMas) << zdeg;
    const Vec3 back = remove_refraction(from_zenith(z1, a1), Vec3(0, 0, 1), atm);
    EXPECT_LE(test::angle_between(back, airless), zdeg <= 30 ? 1.0 * kMas : 20.0 * kMas) << zdeg;
  }
}

TEST(Refraction, NoAtmosphereMeansNoChangeAndBennettIsSelectable) {
  const Vec3 s = from_zenith(0.5, 0.3), up(0, 0, 1);
  EXPECT_EQ(remove_refraction(s, up, Atmosphere{}), s);
  EXPECT_EQ(add_refraction(s, up, Atmosphere{}), s);
  // Bennett at 45 deg apparent elevation, 1010 hPa, 10 C: 0.99 arcmin (its published value).
  const Atmosphere ben{1010.0, 10.0, 0.0, 0.55, RefractionModel::kBennett};
  const double r45 = bennett_refraction_rad(45.0 * kRadPerDeg, ben) / kRadPerArcsec;
  EXPECT_NEAR(r45, 59.2, 1.0);
  // Bennett and refco agree to ~1" at moderate zenith distances.
  const Atmosphere refco{1010.0, 10.0, 0.0, 0.55, RefractionModel::kRefco};
  const Vec3 app = from_zenith(30.0 * kRadPerDeg, 1.0);
  EXPECT_LE(test::angle_between(remove_refraction(app, up, ben), remove_refraction(app, up, refco)),
            1.5 * kRadPerArcsec);
  // Bennett's add and remove are inverse.
  EXPECT_LE(test::angle_between(remove_refraction(add_refraction(app, up, ben), up, ben), app),
            1e-3 * kMas);
}
