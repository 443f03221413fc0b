#include "gravity/harmonic_gravity.hpp"

#include <cmath>

namespace dss::gravity {

HarmonicGravity::HarmonicGravity(std::shared_ptr<const ShaModel> model, int max_degree,
                                 double omega_rad_per_s)
    : model_(std::move(model)),
      degree_(max_degree < model_->degree ? max_degree : model_->degree),
      omega_(omega_rad_per_s),
      harmonic_(model_->c, model_->s, model_->degree, degree_, degree_, model_->radius_m,
                GeographicLib::SphericalHarmonic::FULL) {}

Vec3 HarmonicGravity::acceleration(const Vec3& r_m) const {
  double gx = 0, gy = 0, gz = 0;
  harmonic_(r_m.x(), r_m.y(), r_m.z(), gx, gy, gz);
  const double k = model_->gm_m3_s2 / model_->radius_m;
  const double w2 = omega_ * omega_;
  return Vec3(k * gx + w2 * r_m.x(), k * gy + w2 * r_m.y(), k * gz);
}

double HarmonicGravity::potential(const Vec3& r_m) const {
  const double v = harmonic_(r_m.x(), r_m.y(), r_m.z()) * model_->gm_m3_s2 / model_->radius_m;
  return v + 0.5 * omega_ * omega_ * (r_m.x() * r_m.x() + r_m.y() * r_m.y());
}

HarmonicGravity::Circle HarmonicGravity::circle(double p_m, double z_m) const {
  Circle c;
  c.engine_ = harmonic_.Circle(p_m, z_m, true);
  c.scale_ = model_->gm_m3_s2 / model_->radius_m;
  c.p_m_ = p_m;
  c.omega2_ = omega_ * omega_;
  return c;
}

double HarmonicGravity::Circle::evaluate(double lon_rad, Vec3& acceleration) const {
  double gx = 0, gy = 0, gz = 0;
  const double sl = std::sin(lon_rad), cl = std::cos(lon_rad);
  const double v = engine_(sl, cl, gx, gy, gz);
  acceleration = Vec3(scale_ * gx + omega2_ * p_m_ * cl, scale_ * gy + omega2_ * p_m_ * sl, scale_ * gz);
  return scale_ * v + 0.5 * omega2_ * p_m_ * p_m_;
}

}  // namespace dss::gravity
