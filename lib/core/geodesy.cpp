#include "core/geodesy.hpp"

#include <cmath>

namespace dss {

double meridian_radius_m(const Ellipsoid& e, double lat_rad) {
  const double s = std::sin(lat_rad);
  const double w2 = 1.0 - e.e2() * s * s;
  return e.a_m * (1.0 - e.e2()) / (w2 * std::sqrt(w2));
}

double prime_vertical_radius_m(const Ellipsoid& e, double lat_rad) {
  const double s = std::sin(lat_rad);
  return e.a_m / std::sqrt(1.0 - e.e2() * s * s);
}

double mean_radius_m(const Ellipsoid& e, double lat_rad) {
  return std::sqrt(meridian_radius_m(e, lat_rad) * prime_vertical_radius_m(e, lat_rad));
}

Vec3 position_f_from_geodetic(const Ellipsoid& e, double lat_rad, double lon_rad, double h_m) {
  const double n = prime_vertical_radius_m(e, lat_rad);
  const double cp = std::cos(lat_rad), sp = std::sin(lat_rad);
  return Vec3((n + h_m) * cp * std::cos(lon_rad), (n + h_m) * cp * std::sin(lon_rad),
              (n * (1.0 - e.e2()) + h_m) * sp);
}

double great_circle_rad(double lat1_rad, double lon1_rad, double lat2_rad, double lon2_rad) {
  // Vincenty's special case of the ellipsoid formula for the sphere: well conditioned for
  // every separation, from 0 to pi.
  const double dlon = lon2_rad - lon1_rad;
  const double s1 = std::sin(lat1_rad), c1 = std::cos(lat1_rad);
  const double s2 = std::sin(lat2_rad), c2 = std::cos(lat2_rad);
  const double sd = std::sin(dlon), cd = std::cos(dlon);
  const double a = c2 * sd;
  const double b = c1 * s2 - s1 * c2 * cd;
  return std::atan2(std::hypot(a, b), s1 * s2 + c1 * c2 * cd);
}

double wrap_pi(double a_rad) {
  double w = std::remainder(a_rad, kTwoPi);
  if (w <= -kPi) w += kTwoPi;
  return w;
}

void fold_over_pole(double& lat_rad, double& lon_rad) {
  if (lat_rad > 0.5 * kPi) {
    lat_rad = kPi - lat_rad;
  } else if (lat_rad < -0.5 * kPi) {
    lat_rad = -kPi - lat_rad;
  } else {
    return;
  }
  lon_rad = wrap_pi(lon_rad + kPi);
}

Vec2 north_east_offset_m(const Ellipsoid& e, double lat0_rad, double lon0_rad, double lat_rad,
                         double lon_rad) {
  const double dlat = lat_rad - lat0_rad;
  const double dlon = wrap_pi(lon_rad - lon0_rad);
  return Vec2(meridian_radius_m(e, lat0_rad) * dlat,
              prime_vertical_radius_m(e, lat0_rad) * std::cos(lat0_rad) * dlon);
}

}  // namespace dss
