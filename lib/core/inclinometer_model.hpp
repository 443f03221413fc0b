#pragma once
// Inclinometer measurement model (docs/conventions.md; paper eq. 5-11, 53, 56):
//   raw theta~ -> temperature correction theta^ (eq. 56) -> plane normals n(theta^) (eq. 7)
//   -> sub-sensor misalignment n^ = C(r) n (eq. 53) -> g_A = n^x x n^y / |n^x x n^y| (eq. 6).
// F_A has +z nominally up; a level unit reads theta_x = theta_y = 0 and g_A = [0, 0, -1].
#include "core/status.hpp"
#include "core/types.hpp"

namespace dss {

// The inclinometer part of the calibration (Table 1 less dt and dphi). Axis index 0 = x, 1 = y.
struct InclinometerCalibration {
  Vec3 r_x_rad = Vec3::Zero();  // x sub-sensor misalignment rotation vector
  Vec3 r_y_rad = Vec3::Zero();  // y sub-sensor misalignment rotation vector
  double scale[2] = {1.0, 1.0};             // S, dimensionless
  double k_scale_per_c[2] = {0.0, 0.0};     // K_S, per degC
  double k_zero_rad_per_c[2] = {0.0, 0.0};  // K_Z, rad per degC
  double t_cal_c = 20.0;                    // T_cal
};

struct InclinometerReading {
  double x_rad = 0.0;  // theta~_x
  double y_rad = 0.0;  // theta~_y
  double temp_c = 20.0;
};

// Largest |theta| the model accepts; at 90 deg the plane normals degenerate.
inline constexpr double kMaxTiltAngleRad = 89.0 * kRadPerDeg;

// eq. 7: plane normals of the two sub-sensors.
Vec3 normal_x(double theta_x_rad);
Vec3 normal_y(double theta_y_rad);

// eq. 6-8 with no calibration: g_A from the two angles. Fails on NaN or |theta| > kMaxTiltAngleRad.
Status gravity_a_from_angles(double theta_x_rad, double theta_y_rad, Vec3& g_a);

// Inverse of eq. 8, for simulators: theta_x = atan2(-g_y, -g_z), theta_y = atan2(g_x, -g_z).
void angles_from_gravity_a(const Vec3& g_a, double& theta_x_rad, double& theta_y_rad);

// eq. 56 for one axis.
double temperature_corrected_angle(double theta_raw_rad, double temp_c, double scale,
                                   double k_scale_per_c, double k_zero_rad_per_c, double t_cal_c);

// The whole chain (eq. 56 -> 7 -> 53 -> 6). Output untouched on failure.
Status gravity_a_from_reading(const InclinometerReading& reading,
                              const InclinometerCalibration& cal, Vec3& g_a);

// The chain's stages, which gravity_a_from_reading composes (its derivatives in
// calibration_covariance.cpp move one stage at a time):
//   axis 0 = x, 1 = y: the corrected angle (eq. 56), its nominal normal (eq. 7), the axis's
//   misalignment vector (eq. 53); and eq. 6 from the two mounted normals.
double corrected_angle(int axis, const InclinometerReading& reading, const InclinometerCalibration& cal);
Vec3 nominal_normal(int axis, double theta_rad);
const Vec3& misalignment(int axis, const InclinometerCalibration& cal);
bool angle_in_domain(double theta_rad);  // finite and |theta| <= kMaxTiltAngleRad
Status gravity_a_from_normals(const Vec3& n_x, const Vec3& n_y, Vec3& g_a);

// eq. 11: beta = asin(g_x), gamma = atan(g_y / g_z) (atan2 form), and C_AL = R1(gamma) R2(beta)
// (eq. 9) so that g_A = C_AL [0, 0, -1].
struct TiltAngles {
  double beta_rad = 0.0;
  double gamma_rad = 0.0;
};
TiltAngles tilt_from_gravity_a(const Vec3& g_a);
Mat3 c_al_from_tilt(const TiltAngles& t);

// C_LN of docs/conventions.md: R1(pi) = diag(1, -1, -1).
Mat3 c_ln_nominal();

}  // namespace dss
