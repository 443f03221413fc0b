#include "gravity/field_deflection.hpp"

#include <cmath>

namespace dss::gravity {

namespace {

// The point at planetographic lat on the ellipsoid: distance from the axis and height above
// the equator plane.
void meridian_point(const Ellipsoid& e, double lat_rad, double h_m, double& p_m, double& z_m) {
  const double n = prime_vertical_radius_m(e, lat_rad);
  p_m = (n + h_m) * std::cos(lat_rad);
  z_m = (n * (1.0 - e.e2()) + h_m) * std::sin(lat_rad);
}

Vec3 surface_normal(double lat_rad, double lon_rad) {
  return Vec3(std::cos(lat_rad) * std::cos(lon_rad), std::cos(lat_rad) * std::sin(lon_rad), std::sin(lat_rad));
}

}  // namespace

FieldDeflection::FieldDeflection(std::shared_ptr<const ShaModel> model, int max_degree,
                                 double omega_rad_per_s, const Ellipsoid& surface, const Mat3& c_model_f)
    : harmonic_(std::move(model), max_degree, omega_rad_per_s), surface_(surface), c_model_f_(c_model_f) {
  w0_ = mean_surface_potential();
}

Vec3 FieldDeflection::gravity_f(const Vec3& r_f) const {
  return c_model_f_.transpose() * harmonic_.acceleration(c_model_f_ * r_f);
}

VerticalDeflection FieldDeflection::at(double lat_graphic_rad, double lon_rad, double h_m,
                                       const Vec3& extra_f) const {
  const Vec3 r_f = position_f_from_geodetic(surface_, lat_graphic_rad, lon_rad, h_m);
  return deflection_of_gravity(gravity_f(r_f) + extra_f, lat_graphic_rad, lon_rad);
}

double FieldDeflection::undulation_m(double lat_graphic_rad, double lon_rad) const {
  const Vec3 n = surface_normal(lat_graphic_rad, lon_rad);
  const Vec3 r0 = position_f_from_geodetic(surface_, lat_graphic_rad, lon_rad, 0.0);
  double h = 0.0;
  for (int k = 0; k < 3; ++k) {  // W(r0 + h n) = W0: Newton along the normal, dW/dh = g . n
    const Vec3 rm = c_model_f_ * (r0 + h * n);
    const double w = harmonic_.potential(rm);
    const double dw_dh = harmonic_.acceleration(rm).dot(c_model_f_ * n);
    h -= (w - w0_) / dw_dh;
  }
  return h;
}

GridRow FieldDeflection::row(double lat_graphic_rad, const std::vector<double>& lons_rad) const {
  double p = 0, z = 0;
  meridian_point(surface_, lat_graphic_rad, 0.0, p, z);
  const HarmonicGravity::Circle c = harmonic_.circle(p, z);
  GridRow out;
  out.deflection.reserve(lons_rad.size());
  out.undulation_m.reserve(lons_rad.size());
  for (double lon : lons_rad) {
    Vec3 g;
    const double w = c.evaluate(lon, g);
    out.deflection.push_back(deflection_of_gravity(g, lat_graphic_rad, lon));
    // Bruns: N = (W - W0) / gamma (gamma = |g| . normal, about |g|).
    out.undulation_m.push_back((w - w0_) / -g.dot(surface_normal(lat_graphic_rad, lon)));
  }
  return out;
}

double FieldDeflection::mean_surface_potential() const {
  // Area-weighted mean over a 1-degree grid of cell centres (the cell's area on the ellipsoid is
  // M N cos(phi) dphi dlambda).
  constexpr int kRows = 180, kCols = 360;
  double sum = 0.0, weight = 0.0;
  for (int i = 0; i < kRows; ++i) {
    const double lat = (-90.0 + (i + 0.5) * 180.0 / kRows) * kRadPerDeg;
    double p = 0, z = 0;
    meridian_point(surface_, lat, 0.0, p, z);
    const HarmonicGravity::Circle c = harmonic_.circle(p, z);
    const double w_row = meridian_radius_m(surface_, lat) * prime_vertical_radius_m(surface_, lat) * std::cos(lat);
    for (int j = 0; j < kCols; ++j) {
      Vec3 g;
      sum += w_row * c.evaluate((j + 0.5) * kTwoPi / kCols, g);
      weight += w_row;
    }
  }
  return sum / weight;
}

}  // namespace dss::gravity
