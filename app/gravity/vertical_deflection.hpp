#pragma once
// The deflection of the vertical of a gravity vector (docs/conventions.md): the astronomic
// latitude and longitude Phi, Lambda of the plumb line (up = -g) against the reference
// surface's normal at planetographic (geodetic) phi, lambda: xi = Phi - phi (north),
// eta = (Lambda - lambda) cos phi (east), so that phi = Phi - xi, lambda = Lambda - eta / cos phi.
#include "core/types.hpp"

namespace dss::gravity {

struct VerticalDeflection {
  double xi_rad = 0.0;   // north
  double eta_rad = 0.0;  // east
};

// g_f: gravity (pointing down) in the body-fixed frame; any length.
VerticalDeflection deflection_of_gravity(const Vec3& g_f, double lat_graphic_rad, double lon_rad);

// The tidal acceleration at r (from the body's centre) of a mass GM at `source` (same frame):
// GM (3 (r . u) u - r) / d^3 with u = source / d, to first order in |r| / d.
Vec3 tidal_acceleration(const Vec3& r_m, const Vec3& source_m, double gm_m3_s2);

}  // namespace dss::gravity
