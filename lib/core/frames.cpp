#include "core/frames.hpp"

#include <cmath>

namespace dss {

Mat3 c_fn_from_angles(double lon_rad, double lat_rad, double heading_rad) {
  const double sl = std::sin(lon_rad), cl = std::cos(lon_rad);
  const double sp = std::sin(lat_rad), cp = std::cos(lat_rad);
  const double ss = std::sin(heading_rad), cs = std::cos(heading_rad);
  Mat3 c;
  c << -sl * ss - cl * cs * sp, cl * sp * ss - cs * sl, -cl * cp,  //
      cl * ss - cs * sl * sp, cl * cs + sl * sp * ss, -cp * sl,    //
      cp * cs, -cp * ss, -sp;
  return c;
}

GeoAngles angles_from_c_fn(const Mat3& c) {
  GeoAngles a;
  a.lon_rad = std::atan2(-c(1, 2), -c(0, 2));
  // atan2 instead of asin(-c33): full precision near the poles.
  a.lat_rad = std::atan2(-c(2, 2), std::hypot(c(0, 2), c(1, 2)));
  a.heading_rad = std::atan2(-c(2, 1), c(2, 0));
  return a;
}

Vec3 gravity_f_from_lat_lon(double lat_rad, double lon_rad) {
  const double cp = std::cos(lat_rad);
  return Vec3(-std::cos(lon_rad) * cp, -std::sin(lon_rad) * cp, -std::sin(lat_rad));
}

GeoAngles lat_lon_from_gravity_f(const Vec3& g) {
  GeoAngles a;
  a.lat_rad = std::atan2(-g.z(), std::hypot(g.x(), g.y()));
  a.lon_rad = std::atan2(-g.y(), -g.x());
  return a;
}

Mat3 c_ft_from_lat_lon(double lat_rad, double lon_rad) {
  const double sl = std::sin(lon_rad), cl = std::cos(lon_rad);
  const double sp = std::sin(lat_rad), cp = std::cos(lat_rad);
  Mat3 c;
  c << -sp * cl, -sl, -cp * cl,  //
      -sp * sl, cl, -cp * sl,    //
      cp, 0.0, -sp;
  return c;
}

}  // namespace dss
