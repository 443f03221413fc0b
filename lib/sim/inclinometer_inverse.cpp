#include "sim/inclinometer_inverse.hpp"

#include <cmath>

namespace dss::sim {

namespace {

// The two angles a level-referenced, error-free unit would read for g (inverse of eq. 8).
Vec2 ideal_angles(const Vec3& g) {
  double tx = 0.0, ty = 0.0;
  angles_from_gravity_a(g, tx, ty);
  return {tx, ty};
}

bool forward(const Vec2& raw, double temp_c, const InclinometerCalibration& cal, Vec2& angles) {
  InclinometerReading r;
  r.x_rad = raw(0);
  r.y_rad = raw(1);
  r.temp_c = temp_c;
  Vec3 g;
  if (gravity_a_from_reading(r, cal, g) != Status::kOk) return false;
  angles = ideal_angles(g);
  return true;
}

}  // namespace

Status raw_reading_for_gravity(const Vec3& g_a, double temp_c, const InclinometerCalibration& cal,
                               InclinometerReading& out) {
  if (!g_a.allFinite() || std::fabs(g_a.norm() - 1.0) > 1e-9 || !std::isfinite(temp_c) ||
      !(g_a.z() < 0.0)) {
    return Status::kInvalidInput;
  }
  const Vec2 target = ideal_angles(g_a);
  // Start from eq. 56 inverted about the misalignment-free angles.
  const double dt = temp_c - cal.t_cal_c;
  Vec2 raw;
  for (int k = 0; k < 2; ++k) {
    const double gain = cal.scale[k] * (1.0 + cal.k_scale_per_c[k] * dt);
    if (!(std::fabs(gain) > 1e-9) || !std::isfinite(gain)) return Status::kInvalidInput;
    raw(k) = (target(k) - cal.k_zero_rad_per_c[k] * dt) / gain;
  }
  constexpr double kStep = 1e-6;  // central differences: error ~ h^2 * curvature, negligible
  for (int iter = 0; iter < 30; ++iter) {
    Vec2 now;
    if (!forward(raw, temp_c, cal, now)) return Status::kNoConvergence;
    const Vec2 residual = now - target;
    if (residual.cwiseAbs().maxCoeff() < 1e-14) {
      out.x_rad = raw(0);
      out.y_rad = raw(1);
      out.temp_c = temp_c;
      return Status::kOk;
    }
    Mat2 jac;
    for (int k = 0; k < 2; ++k) {
      Vec2 lo = raw, hi = raw, f_lo, f_hi;
      lo(k) -= kStep;
      hi(k) += kStep;
      if (!forward(lo, temp_c, cal, f_lo) || !forward(hi, temp_c, cal, f_hi)) {
        return Status::kNoConvergence;
      }
      jac.col(k) = (f_hi - f_lo) / (2.0 * kStep);
    }
    if (!(std::fabs(jac.determinant()) > 1e-12)) return Status::kNoConvergence;
    raw -= jac.inverse() * residual;
  }
  return Status::kNoConvergence;
}

}  // namespace dss::sim
