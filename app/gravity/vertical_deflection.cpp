#include "gravity/vertical_deflection.hpp"

#include <cmath>

#include "core/geodesy.hpp"

namespace dss::gravity {

VerticalDeflection deflection_of_gravity(const Vec3& g_f, double lat_graphic_rad, double lon_rad) {
  const Vec3 up = -g_f.normalized();
  const double lat_astro = std::atan2(up.z(), std::hypot(up.x(), up.y()));
  const double lon_astro = std::atan2(up.y(), up.x());
  VerticalDeflection d;
  d.xi_rad = lat_astro - lat_graphic_rad;
  d.eta_rad = wrap_pi(lon_astro - lon_rad) * std::cos(lat_graphic_rad);
  return d;
}

Vec3 tidal_acceleration(const Vec3& r_m, const Vec3& source_m, double gm_m3_s2) {
  const double d = source_m.norm();
  const Vec3 u = source_m / d;
  return gm_m3_s2 / (d * d * d) * (3.0 * r_m.dot(u) * u - r_m);
}

}  // namespace dss::gravity
