#pragma once
// Reference ellipsoid, radii of curvature, geodetic <-> planet-fixed position, and a
// numerically stable great-circle angle (eq. 57 in atan2 form: the acos form cannot resolve
// below ~1e-8 rad).
#include "core/types.hpp"

namespace dss {

struct Ellipsoid {
  double a_m;  // equatorial radius
  double f;    // flattening
  double e2() const { return f * (2.0 - f); }
};

inline constexpr Ellipsoid kWgs84{6378137.0, 1.0 / 298.257223563};

// Meridional radius of curvature M(phi).
double meridian_radius_m(const Ellipsoid& e, double lat_rad);
// Prime-vertical radius of curvature N(phi).
double prime_vertical_radius_m(const Ellipsoid& e, double lat_rad);
// Gaussian mean radius sqrt(M N): converts small ground angles to metres.
double mean_radius_m(const Ellipsoid& e, double lat_rad);

// Planet-fixed position of a point at geodetic (lat, lon, h).
Vec3 position_f_from_geodetic(const Ellipsoid& e, double lat_rad, double lon_rad, double h_m);

// Central angle between two points on the unit sphere given by (lat, lon), in radians.
double great_circle_rad(double lat1_rad, double lon1_rad, double lat2_rad, double lon2_rad);

// North and east offsets (m) of (lat, lon) from (lat0, lon0): north = M(phi0) dphi,
// east = N(phi0) cos(phi0) dlon, with dlon wrapped to (-pi, pi].
Vec2 north_east_offset_m(const Ellipsoid& e, double lat0_rad, double lon0_rad, double lat_rad,
                         double lon_rad);

// Wrap an angle to (-pi, pi].
double wrap_pi(double a_rad);

// A latitude pushed past a pole by a correction (deflection, the calibration's dphi) folded back
// over it: |lat| <= pi/2, and the longitude moves to the other side (wrapped to (-pi, pi]).
void fold_over_pole(double& lat_rad, double& lon_rad);

}  // namespace dss
