#include "core/inclinometer_model.hpp"

#include <cmath>

#include "core/rotations.hpp"

namespace dss {

Vec3 normal_x(double theta_x_rad) {
  return Vec3(0.0, std::cos(theta_x_rad), -std::sin(theta_x_rad));
}

Vec3 normal_y(double theta_y_rad) {
  return Vec3(std::cos(theta_y_rad), 0.0, std::sin(theta_y_rad));
}

bool angle_in_domain(double a) { return std::isfinite(a) && std::fabs(a) <= kMaxTiltAngleRad; }

Status gravity_a_from_normals(const Vec3& n_x, const Vec3& n_y, Vec3& g_a) {
  const Vec3 c = n_x.cross(n_y);
  const double norm = c.norm();
  if (!(norm > 1e-12) || !std::isfinite(norm)) return Status::kInvalidInput;
  g_a = c / norm;
  return Status::kOk;
}

Status gravity_a_from_angles(double theta_x_rad, double theta_y_rad, Vec3& g_a) {
  if (!angle_in_domain(theta_x_rad) || !angle_in_domain(theta_y_rad)) return Status::kInvalidInput;
  return gravity_a_from_normals(normal_x(theta_x_rad), normal_y(theta_y_rad), g_a);
}

void angles_from_gravity_a(const Vec3& g, double& theta_x_rad, double& theta_y_rad) {
  theta_x_rad = std::atan2(-g.y(), -g.z());
  theta_y_rad = std::atan2(g.x(), -g.z());
}

double temperature_corrected_angle(double theta_raw_rad, double temp_c, double scale,
                                   double k_scale_per_c, double k_zero_rad_per_c, double t_cal_c) {
  const double dt = temp_c - t_cal_c;
  return scale * theta_raw_rad * (1.0 + k_scale_per_c * dt) + k_zero_rad_per_c * dt;
}

double corrected_angle(int axis, const InclinometerReading& r, const InclinometerCalibration& cal) {
  return temperature_corrected_angle(axis == 0 ? r.x_rad : r.y_rad, r.temp_c, cal.scale[axis],
                                     cal.k_scale_per_c[axis], cal.k_zero_rad_per_c[axis], cal.t_cal_c);
}

Vec3 nominal_normal(int axis, double theta_rad) { return axis == 0 ? normal_x(theta_rad) : normal_y(theta_rad); }

const Vec3& misalignment(int axis, const InclinometerCalibration& cal) {
  return axis == 0 ? cal.r_x_rad : cal.r_y_rad;
}

Status gravity_a_from_reading(const InclinometerReading& r, const InclinometerCalibration& cal,
                              Vec3& g_a) {
  if (!angle_in_domain(r.x_rad) || !angle_in_domain(r.y_rad) || !std::isfinite(r.temp_c)) {
    return Status::kInvalidInput;
  }
  Vec3 n[2];
  for (int axis = 0; axis < 2; ++axis) {
    const double t = corrected_angle(axis, r, cal);
    if (!angle_in_domain(t)) return Status::kInvalidInput;
    n[axis] = rotation_from_vector(misalignment(axis, cal)) * nominal_normal(axis, t);
  }
  return gravity_a_from_normals(n[0], n[1], g_a);
}

TiltAngles tilt_from_gravity_a(const Vec3& g) {
  TiltAngles t;
  t.beta_rad = std::asin(std::fmax(-1.0, std::fmin(1.0, g.x())));
  t.gamma_rad = std::atan2(-g.y(), -g.z());
  return t;
}

Mat3 c_al_from_tilt(const TiltAngles& t) { return rot1(t.gamma_rad) * rot2(t.beta_rad); }

Mat3 c_ln_nominal() { return Vec3(1.0, -1.0, -1.0).asDiagonal(); }

}  // namespace dss
