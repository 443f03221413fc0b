#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "astro/earth_orientation.hpp"
#include "core/rotations.hpp"
#include "erfa_helpers.hpp"

using namespace dss;
using namespace dss::astro;

namespace {

constexpr double kMas = kRadPerArcsec * 1e-3;

struct Epoch {
  JulianDate tt, ut1;
  double xp, yp;
};

// Random epochs 1990-2040 through ERFA's own time scales (dut1 random in +-0.9 s).
std::vector<Epoch> random_epochs(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::int64_t> t_us(631152000LL * 1000000, 2208988800LL * 1000000);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Epoch> out;
  for (int k = 0; k < n; ++k) {
    double u1, u2, a1, a2, t1, t2, b1, b2;
    test::erfa_utc_from_posix_us(t_us(rng), u1, u2);
    eraUtctai(u1, u2, &a1, &a2);
    eraTaitt(a1, a2, &t1, &t2);
    eraUtcut1(u1, u2, 0.9 * u(rng), &b1, &b2);
    out.push_back({{t1, t2}, {b1, b2}, 0.6 * u(rng) * kRadPerArcsec, 0.6 * u(rng) * kRadPerArcsec});
  }
  return out;
}

Mat3 erfa_c2t(const Epoch& e) {
  double r[3][3];
  eraC2t06a(e.tt.jd1, e.tt.jd2, e.ut1.jd1, e.ut1.jd2, e.xp, e.yp, r);
  return test::to_mat(r);
}

double max_c_fi_error_rad(NutationFn nut, int n) {
  double worst = 0.0;
  for (const Epoch& e : random_epochs(n, 11)) {
    EarthOrientation eo;
    EXPECT_EQ(eo.compute(e.tt, e.ut1, EarthOrientationParams{0, e.xp, e.yp, 0, 0}, nut), Status::kOk);
    worst = std::max(worst, test::rotation_difference_rad(eo.c_fi(), erfa_c2t(e)));
  }
  return worst;
}

}  // namespace

TEST(EarthOrientation, CfiMatchesEraC2t06aWithin2MasUsing2000B) {
  const double worst = max_c_fi_error_rad(&nutation_iau2000b, 500);
  std::printf("C_FI (2000B) vs eraC2t06a, 500 epochs 1990-2040: max %.3f mas\n", worst / kMas);
  EXPECT_LE(worst, 2.0 * kMas);
}

TEST(EarthOrientation, CfiMatchesEraC2t06aWithin005MasUsing2000A) {
  const double worst = max_c_fi_error_rad(&nutation_iau2000a, 200);
  std::printf("C_FI (2000A) vs eraC2t06a, 200 epochs 1990-2040: max %.4f mas\n", worst / kMas);
  EXPECT_LE(worst, 0.05 * kMas);
}

TEST(EarthOrientation, SeriesMatchErfaTermByTerm) {
  for (const Epoch& e : random_epochs(200, 5)) {
    double dp, de, dpe, dee;
    nutation_iau2000b(e.tt, dp, de);
    eraNut00b(e.tt.jd1, e.tt.jd2, &dpe, &dee);
    EXPECT_NEAR(dp, dpe, 1e-6 * kMas);
    EXPECT_NEAR(de, dee, 1e-6 * kMas);
    nutation_iau2000a(e.tt, dp, de);
    eraNut00a(e.tt.jd1, e.tt.jd2, &dpe, &dee);
    EXPECT_NEAR(dp, dpe, 1e-6 * kMas);
    EXPECT_NEAR(de, dee, 1e-6 * kMas);
    double x, y, s;
    eraXys06a(e.tt.jd1, e.tt.jd2, &x, &y, &s);
    EXPECT_NEAR(cio_locator_s(e.tt, x, y), eraS06(e.tt.jd1, e.tt.jd2, x, y), 1e-6 * kMas);
    const CipCoordinates c = cip_coordinates(e.tt, 0, 0, &nutation_iau2000a);
    EXPECT_NEAR(c.x, x, 1e-3 * kMas);
    EXPECT_NEAR(c.y, y, 1e-3 * kMas);
    EXPECT_NEAR(earth_rotation_angle(e.ut1), eraEra00(e.ut1.jd1, e.ut1.jd2), 1e-12);
    EXPECT_NEAR(tio_locator_s_prime(e.tt), eraSp00(e.tt.jd1, e.tt.jd2), 1e-18);
    EXPECT_NEAR(mean_obliquity_iau2006(e.tt), eraObl06(e.tt.jd1, e.tt.jd2), 1e-15);
  }
}

TEST(EarthOrientation, CipOffsetsMoveTheCip) {
  const Epoch e = random_epochs(1, 9)[0];
  EarthOrientation a, b;
  ASSERT_EQ(a.compute(e.tt, e.ut1, {}), Status::kOk);
  ASSERT_EQ(b.compute(e.tt, e.ut1, EarthOrientationParams{0, 0, 0, 0.3 * kMas, -0.2 * kMas}),
            Status::kOk);
  EXPECT_NEAR(b.cip().x - a.cip().x, 0.3 * kMas, 1e-15);
  EXPECT_NEAR(b.cip().y - a.cip().y, -0.2 * kMas, 1e-15);
  // ERFA's route for dX, dY: X, Y corrected, then s and the matrix from them.
  double x, y, s, rc2i[3][3];
  eraXys06a(e.tt.jd1, e.tt.jd2, &x, &y, &s);
  eraC2ixys(x + 0.3 * kMas, y - 0.2 * kMas, s, rc2i);
  EXPECT_LE(test::rotation_difference_rad(b.c2i(), test::to_mat(rc2i)), 2.0 * kMas);
}

TEST(EarthOrientation, FastPathTurnsAboutTheCipAndReportsItsError) {
  // Error of the fast path (Q and W held, ERA advanced) against the full reduction, and of the
  // paper's first-order form R3(omega dt) C_FI about ITRS z, as functions of the interval.
  const double intervals_s[] = {1, 10, 60, 600, 3600, 6 * 3600.0};
  std::printf("fast path error vs full reduction (max over 50 epochs, |xp|,|yp| <= 0.6\"):\n");
  std::printf("  interval_s   cip_mas   itrs_z_mas\n");
  for (double dt : intervals_s) {
    double worst_cip = 0.0, worst_z = 0.0;
    for (const Epoch& e : random_epochs(50, 21)) {
      const EarthOrientationParams eop{0, e.xp, e.yp, 0, 0};
      EarthOrientation base, later;
      ASSERT_EQ(base.compute(e.tt, e.ut1, eop), Status::kOk);
      ASSERT_EQ(later.compute(e.tt.plus_seconds(dt), e.ut1.plus_seconds(dt), eop), Status::kOk);
      worst_cip = std::max(worst_cip,
                           test::rotation_difference_rad(base.c_fi_advanced(dt), later.c_fi()));
      const Mat3 about_z = rot3(kEraRateRadPerS * dt) * base.c_fi();
      worst_z = std::max(worst_z, test::rotation_difference_rad(about_z, later.c_fi()));
      // The matrix and the vector forms agree.
      const Vec3 v = Vec3(0.3, -0.5, 0.8).normalized();
      EXPECT_LE((base.rotate_about_cip(v, kEraRateRadPerS * dt) -
                 base.cip_rotation(kEraRateRadPerS * dt) * v).norm(), 1e-15);
      EXPECT_LE((base.c_fi_advanced(dt) - base.cip_rotation(kEraRateRadPerS * dt) * base.c_fi())
                    .norm(), 1e-14);
    }
    std::printf("  %10.0f %9.3f %12.3f\n", dt, worst_cip / kMas, worst_z / kMas);
    if (dt <= 60) {
      EXPECT_LE(worst_cip, 0.2 * kMas);
    }
    if (dt <= 3600) {
      EXPECT_LE(worst_cip, 6.0 * kMas);
    }
    if (dt >= 3600) {
      EXPECT_GT(worst_z, 5.0 * worst_cip);  // about ITRS z is much worse
    }
  }
}

TEST(EarthOrientation, RejectsNonFiniteInputAndLeavesStateAlone) {
  EarthOrientation eo;
  const Mat3 before = eo.c_fi();
  EXPECT_EQ(eo.compute(JulianDate{NAN, 0}, JulianDate{}, {}), Status::kInvalidInput);
  EXPECT_EQ(eo.c_fi(), before);
}
