#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/frames.hpp"
#include "core/geodesy.hpp"
#include "core/rotations.hpp"

using namespace dss;

TEST(Rotations, PassiveElementaryRotationsMatchHandValues) {
  // A passive rotation by +90 deg about z maps the old x axis onto the new -y axis.
  const Vec3 x = rot3(kPi / 2) * Vec3::UnitX();
  EXPECT_NEAR(x.x(), 0.0, 1e-15);
  EXPECT_NEAR(x.y(), -1.0, 1e-15);
  const Vec3 y = rot1(kPi / 2) * Vec3::UnitY();
  EXPECT_NEAR(y.z(), -1.0, 1e-15);
  const Vec3 z = rot2(kPi / 2) * Vec3::UnitZ();
  EXPECT_NEAR(z.x(), -1.0, 1e-15);
  EXPECT_NEAR((rot1(kPi) - Vec3(1, -1, -1).asDiagonal().toDenseMatrix()).norm(), 0.0, 1e-15);
}

TEST(Rotations, RotationFromVectorIsExpOfMinusSkew) {
  const Vec3 r(0.3, -0.2, 0.5);
  const Mat3 c = rotation_from_vector(r);
  EXPECT_NEAR((c * c.transpose() - Mat3::Identity()).norm(), 0.0, 1e-14);
  EXPECT_NEAR(c.determinant(), 1.0, 1e-14);
  // Passive: the rotation axis is fixed, and for small r, C ~ I - [r]x.
  EXPECT_NEAR((c * r - r).norm(), 0.0, 1e-14);
  const Vec3 small(1e-6, 2e-6, -3e-6);
  EXPECT_NEAR((rotation_from_vector(small) - (Mat3::Identity() - skew(small))).norm(), 0.0, 1e-11);
  // exp(-[r]x) about z by a equals the passive R3(a).
  EXPECT_NEAR((rotation_from_vector(Vec3(0, 0, 0.7)) - rot3(0.7)).norm(), 0.0, 1e-15);
}

TEST(Frames, CfnMatchesNedTimesHeading) {
  // eq. 2 must equal C_FT C_TN with C_NT = R3(psi).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const double lat = u(rng) * 1.5, lon = u(rng) * kPi, psi = u(rng) * kPi;
    const Mat3 expect = c_ft_from_lat_lon(lat, lon) * rot3(psi).transpose();
    EXPECT_NEAR((c_fn_from_angles(lon, lat, psi) - expect).norm(), 0.0, 1e-14);
    const GeoAngles back = angles_from_c_fn(c_fn_from_angles(lon, lat, psi));
    EXPECT_NEAR(back.lat_rad, lat, 1e-14);
    EXPECT_NEAR(wrap_pi(back.lon_rad - lon), 0.0, 1e-14);
    EXPECT_NEAR(wrap_pi(back.heading_rad - psi), 0.0, 1e-13);
  }
}

TEST(Frames, HandWorkedCfnAtTorontoHeadingEast) {
  // Heading east (psi = 90 deg): F_N's x axis is local east, so column 0 of C_FN is east.
  const double lat = 43.0 * kRadPerDeg, lon = -79.0 * kRadPerDeg;
  const Mat3 c = c_fn_from_angles(lon, lat, kPi / 2);
  EXPECT_NEAR(c(0, 0), -std::sin(lon), 1e-15);
  EXPECT_NEAR(c(1, 0), std::cos(lon), 1e-15);
  EXPECT_NEAR(c(2, 0), 0.0, 1e-15);
  // Column 2 is down: -[cos lat cos lon, cos lat sin lon, sin lat].
  EXPECT_NEAR(c(2, 2), -std::sin(lat), 1e-15);
}

TEST(Frames, GravityRoundTripAndSigns) {
  const Vec3 g = gravity_f_from_lat_lon(0.0, 0.0);
  EXPECT_NEAR((g - Vec3(-1, 0, 0)).norm(), 0.0, 1e-15);  // down at (0, 0) is -x of ITRS
  const Vec3 n = gravity_f_from_lat_lon(kPi / 2, 0.3);
  EXPECT_NEAR(n.z(), -1.0, 1e-15);
  const GeoAngles a = lat_lon_from_gravity_f(3.0 * gravity_f_from_lat_lon(-0.4, 2.9));
  EXPECT_NEAR(a.lat_rad, -0.4, 1e-15);
  EXPECT_NEAR(a.lon_rad, 2.9, 1e-15);
}

TEST(Geodesy, RadiiAndGreatCircle) {
  // WGS 84: M(0) = a(1-e^2) = 6335439.327 m, N(0) = a, M(90) = N(90) = a / sqrt(1-e^2).
  EXPECT_NEAR(meridian_radius_m(kWgs84, 0.0), 6335439.327, 1e-3);
  EXPECT_NEAR(prime_vertical_radius_m(kWgs84, 0.0), 6378137.0, 1e-9);
  EXPECT_NEAR(meridian_radius_m(kWgs84, kPi / 2), 6399593.626, 1e-3);
  // Tiny separations resolve (the acos form returns 0 below ~1e-8 rad).
  EXPECT_NEAR(great_circle_rad(0.5, 0.1, 0.5 + 1e-12, 0.1), 1e-12, 1e-16);
  EXPECT_NEAR(great_circle_rad(0.0, 0.0, 0.0, kPi), kPi, 1e-15);
  // Equal latitudes across the antimeridian: 2 asin(cos(lat) sin(dlon / 2)).
  EXPECT_NEAR(great_circle_rad(0.3, 3.1, 0.3, -3.1),
              2 * std::asin(std::cos(0.3) * std::sin((2 * kPi - 6.2) / 2)), 1e-15);
  const Vec2 ne = north_east_offset_m(kWgs84, 0.0, kPi - 1e-7, 1e-7, -kPi + 1e-7);
  EXPECT_NEAR(ne.x(), 1e-7 * 6335439.327, 1e-6);
  EXPECT_NEAR(ne.y(), 2e-7 * 6378137.0, 1e-6);
}

TEST(Geodesy, ALatitudePastAPoleIsFoldedBackOverIt) {
  const double eps = 1e-4;
  double lat = 0.5 * kPi + eps, lon = 0.3;  // just past the north pole
  fold_over_pole(lat, lon);
  EXPECT_NEAR(lat, 0.5 * kPi - eps, 1e-15);
  EXPECT_NEAR(lon, 0.3 - kPi, 1e-15);
  lat = -0.5 * kPi - eps, lon = -3.0;  // past the south pole, across the antimeridian
  fold_over_pole(lat, lon);
  EXPECT_NEAR(lat, -0.5 * kPi + eps, 1e-15);
  EXPECT_NEAR(lon, wrap_pi(-3.0 + kPi), 1e-15);
  lat = 0.5 * kPi, lon = 1.0;  // the pole itself and everything inside stay as they are
  fold_over_pole(lat, lon);
  EXPECT_EQ(lat, 0.5 * kPi);
  EXPECT_EQ(lon, 1.0);
  // The same point on the sphere before and after.
  lat = 0.5 * kPi + 0.01, lon = 2.0;
  const Vec3 before(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
  fold_over_pole(lat, lon);
  const Vec3 after(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
  EXPECT_LT((before - after).norm(), 1e-14);
}
