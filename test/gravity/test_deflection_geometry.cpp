// The deflection geometry against closed forms: the centrifugal term on a rotating sphere, the
// tide of a distant mass, and the sign convention phi = Phi - xi, lambda = Lambda - eta / cos phi.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "core/geodesy.hpp"
#include "gravity/field_deflection.hpp"
#include "gravity/vertical_deflection.hpp"

namespace dss::gravity {
namespace {

std::shared_ptr<ShaModel> point_mass(double radius_m, double gm) {
  auto m = std::make_shared<ShaModel>();
  m->radius_m = radius_m;
  m->gm_m3_s2 = gm;
  m->degree = 2;
  m->c.assign(6, 0.0);
  m->sigma_c.assign(6, 0.0);
  m->s.assign(3, 0.0);
  m->sigma_s.assign(3, 0.0);
  m->c[0] = 1.0;
  return m;
}

TEST(DeflectionGeometry, PlumbLineOfAGivenDirectionGivesItsAstronomicAngles) {
  const double lat = 0.3, lon = -2.0, lat_a = lat + 1e-4, lon_a = lon - 2e-4;
  const Vec3 up(std::cos(lat_a) * std::cos(lon_a), std::cos(lat_a) * std::sin(lon_a), std::sin(lat_a));
  const VerticalDeflection d = deflection_of_gravity(-3.7 * up, lat, lon);
  EXPECT_NEAR(d.xi_rad, 1e-4, 1e-15);                  // phi = Phi - xi
  EXPECT_NEAR(d.eta_rad, -2e-4 * std::cos(lat), 1e-15);  // lambda = Lambda - eta / cos phi
}

TEST(DeflectionGeometry, CentrifugalTermOnARotatingSphereTiltsThePlumbLinePoleward) {
  const double r = 1737.4e3, gm = 4.9028e12, w = 2.6617e-6;
  const FieldDeflection f(point_mass(r, gm), 2, w, Ellipsoid{r, 0.0}, Mat3::Identity());
  for (double lat_deg : {-60.0, -10.0, 45.0, 80.0}) {
    const double lat = lat_deg * kRadPerDeg;
    const VerticalDeflection d = f.at(lat, 1.0, 0.0);
    const double g = gm / (r * r);
    const double expected = std::atan2(w * w * r * std::sin(lat) * std::cos(lat), g - w * w * r * std::cos(lat) * std::cos(lat));
    EXPECT_NEAR(d.xi_rad, expected, 1e-14) << lat_deg;
    EXPECT_NEAR(d.eta_rad, 0.0, 1e-15) << lat_deg;
  }
}

TEST(DeflectionGeometry, TideOfADistantMassTiltsThePlumbLineAwayFromIt) {
  // Earth along +x of a Moon-sized sphere: at 45 deg east of the sub-Earth point the tidal pull
  // toward it is 3/2 GM R / d^3; the down direction leans toward the Earth, the plumb line's
  // longitude moves east, away from it (eta > 0).
  const double r = 1737.4e3, gm = 4.9028e12, gm_e = 3.986004418e14, dist = 384400e3;
  const FieldDeflection f(point_mass(r, gm), 2, 0.0, Ellipsoid{r, 0.0}, Mat3::Identity());
  const double lon = 45.0 * kRadPerDeg;
  const Vec3 site = position_f_from_geodetic(Ellipsoid{r, 0.0}, 0.0, lon, 0.0);
  const VerticalDeflection d = f.at(0.0, lon, 0.0, tidal_acceleration(site, Vec3(dist, 0, 0), gm_e));
  const double expected = 1.5 * gm_e * r / (dist * dist * dist) / (gm / (r * r));
  EXPECT_NEAR(d.eta_rad, expected, 2e-3 * expected);
  EXPECT_NEAR(d.xi_rad, 0.0, 1e-15);
  EXPECT_NEAR(d.eta_rad * kArcsecPerRad, 2.3, 0.1);  // the 2.3" of docs/bodies.md
}

}  // namespace
}  // namespace dss::gravity
