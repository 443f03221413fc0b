#pragma once
// Frames of DSS.md §3: C_FN from longitude, geodetic latitude and heading (eq. 2) and back
// (eq. 3, with the corrected atan2 forms), and the gravity direction g_F <-> (lat, lon) (eq. 13).
#include "core/types.hpp"

namespace dss {

struct GeoAngles {
  double lat_rad = 0.0;      // geodetic (or astronomic, before the deflection is applied)
  double lon_rad = 0.0;      // east longitude, (-pi, pi]
  double heading_rad = 0.0;  // azimuth of the navigation x axis, from north toward east
};

// eq. 2: maps vectors from the level navigation frame F_N into the planet-fixed frame F_F.
Mat3 c_fn_from_angles(double lon_rad, double lat_rad, double heading_rad);

// eq. 3 (corrected): lambda = atan2(-c23, -c13), phi = asin(-c33), psi = atan2(-c32, c31).
GeoAngles angles_from_c_fn(const Mat3& c_fn);

// eq. 13: unit gravity (pointing down) in F_F.
Vec3 gravity_f_from_lat_lon(double lat_rad, double lon_rad);

// Inverse of eq. 13 for any non-zero vector (its norm is ignored): atan2 forms, no asin.
GeoAngles lat_lon_from_gravity_f(const Vec3& g_f);

// C_FT: columns are the local north, east and down unit vectors in F_F.
Mat3 c_ft_from_lat_lon(double lat_rad, double lon_rad);

}  // namespace dss
