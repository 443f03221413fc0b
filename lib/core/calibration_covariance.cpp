#include "core/calibration_covariance.hpp"

#include <cmath>

#include "core/covariance.hpp"
#include "core/frames.hpp"
#include "core/rotations.hpp"

namespace dss {

namespace {

// Relative tolerance of the symmetry and semi-definiteness checks (printed values round).
constexpr double kCovTolerance = 1e-9;
// Central-difference step of eq. 56's parameters (dimensionless, per degC, rad per degC):
// the angle is linear in each, so the difference is exact but for rounding (~1e-16 / h).
constexpr double kStep = 1e-7;

// The temperature-model parameters of one axis: 0 S, 1 K_S, 2 K_Z (their Table 1 columns are
// kCalSx, kCalKSx, kCalKZx plus the axis).
double& scale_param(InclinometerCalibration& c, int which, int axis) {
  return which == 0 ? c.scale[axis] : which == 1 ? c.k_scale_per_c[axis] : c.k_zero_rad_per_c[axis];
}
constexpr int kScaleColumns[3] = {kCalSx, kCalKSx, kCalKZx};

// Cholesky of a symmetric matrix with unit-size diagonal (a correlation matrix), allowing zero
// pivots: positive semi-definite when no pivot falls below -kCovTolerance and a zero pivot's
// column below it is zero too (as it must be for a semi-definite matrix). Loops, no temporaries.
bool semi_definite(const CalibrationCovMatrix& a) {
  CalibrationCovMatrix l = CalibrationCovMatrix::Zero();
  constexpr double kPivot = 1e-12;  // a pivot this small is zero (correlation units)
  for (int k = 0; k < kCalibrationParams; ++k) {
    double d = a(k, k);
    for (int j = 0; j < k; ++j) d -= l(k, j) * l(k, j);
    if (d < -kCovTolerance) return false;
    const bool zero = d <= kPivot;
    for (int i = k + 1; i < kCalibrationParams; ++i) {
      double v = a(i, k);
      for (int j = 0; j < k; ++j) v -= l(i, j) * l(k, j);
      if (zero) {
        if (std::fabs(v) > 1e-6) return false;  // a dependent direction must carry no covariance
      } else {
        l(i, k) = v / std::sqrt(d);
      }
    }
    l(k, k) = zero ? 0.0 : std::sqrt(d);
  }
  return true;
}

// d(C(r) v)/dr for C(r) = exp(-[r]x) (rotations.hpp): [C v]x J(-r), J the left Jacobian of
// SO(3), J(-r) = I - a [r]x + b [r]x^2, a = (1 - cos t) / t^2, b = (t - sin t) / t^3, t = |r|.
Mat3 rotated_normal_by_vector(const Vec3& r, const Vec3& rotated) {
  const double t = r.norm();
  const double t2 = t * t;
  // Series below 1e-4 rad: the next terms are below 1e-17.
  const double a = t < 1e-4 ? 0.5 - t2 / 24.0 : (1.0 - std::cos(t)) / t2;
  const double b = t < 1e-4 ? 1.0 / 6.0 - t2 / 120.0 : (t - std::sin(t)) / (t2 * t);
  const Mat3 k = skew(r);
  return skew(rotated) * (Mat3::Identity() - a * k + b * k * k);
}

// The axis's six columns (its misalignment vector, S, K_S, K_Z): each parameter moves only its
// own axis's normal n (eq. 53, 7, 56), and g_A = c / |c|, c = n_x x n_y (eq. 6), moves with it by
// dg = (I - g g^T) / |c| dc. The angle's response to S, K_S, K_Z is eq. 56's own (linear, so its
// central difference is exact); the nominal normal's derivative is the normal a quarter turn on.
Status axis_columns(int axis, const InclinometerReading& reading, const InclinometerCalibration& cal,
                    const Mat3& mount, const Vec3 (&n)[2], const Vec3& g, CalibrationJacobian& out) {
  const double c_norm = n[0].cross(n[1]).norm();
  const Mat3 dg_dc = (Mat3::Identity() - g * g.transpose()) / c_norm;
  const Mat3 dg_dn = axis == 0 ? Mat3(dg_dc * -skew(n[1])) : Mat3(dg_dc * skew(n[0]));
  const Vec3& r = misalignment(axis, cal);
  out.block<3, 3>(0, axis == 0 ? kCalRx1 : kCalRy1) = dg_dn * rotated_normal_by_vector(r, n[axis]);
  const double angle = corrected_angle(axis, reading, cal);
  const Vec3 dn_dangle = mount * nominal_normal(axis, angle + 0.5 * kPi);
  for (int which = 0; which < 3; ++which) {
    InclinometerCalibration plus = cal, minus = cal;
    scale_param(plus, which, axis) += kStep;
    scale_param(minus, which, axis) -= kStep;
    const double dangle = (corrected_angle(axis, reading, plus) - corrected_angle(axis, reading, minus)) / (2.0 * kStep);
    out.col(kScaleColumns[which] + axis) = dg_dn * dn_dangle * dangle;
  }
  return std::isfinite(c_norm) && c_norm > 1e-12 ? Status::kOk : Status::kInvalidInput;
}

}  // namespace

Status calibration_cov_valid(const CalibrationCovMatrix& p) {
  if (!p.allFinite()) return Status::kInvalidInput;
  // In correlation form, so that parameters of very different units weigh alike.
  Eigen::Matrix<double, kCalibrationParams, 1> inv_sd;
  for (int i = 0; i < kCalibrationParams; ++i) {
    if (p(i, i) < 0.0) return Status::kInvalidInput;
    inv_sd(i) = p(i, i) > 0.0 ? 1.0 / std::sqrt(p(i, i)) : 0.0;
  }
  for (int i = 0; i < kCalibrationParams; ++i) {
    for (int j = i + 1; j < kCalibrationParams; ++j) {
      const double scale = std::sqrt(p(i, i) * p(j, j));
      if (std::fabs(p(i, j) - p(j, i)) > kCovTolerance * scale) return Status::kInvalidInput;
      // A zero variance allows no covariance; a correlation beyond 1 is no covariance at all.
      if (std::fabs(p(i, j)) > (1.0 + kCovTolerance) * scale) return Status::kInvalidInput;
    }
  }
  const CalibrationCovMatrix corr = inv_sd.asDiagonal() * p * inv_sd.asDiagonal();
  return semi_definite(0.5 * (corr + corr.transpose())) ? Status::kOk : Status::kInvalidInput;
}

Status inclinometer_jacobian(const InclinometerReading& reading, const InclinometerCalibration& cal,
                             CalibrationJacobian& out) {
  out.setZero();
  // The model's stages at the reading, with gravity_a_from_reading's domain checks.
  if (!angle_in_domain(reading.x_rad) || !angle_in_domain(reading.y_rad) || !std::isfinite(reading.temp_c))
    return Status::kInvalidInput;
  Mat3 mount[2];
  Vec3 n[2];
  for (int axis = 0; axis < 2; ++axis) {
    const double angle = corrected_angle(axis, reading, cal);
    if (!angle_in_domain(angle)) return Status::kInvalidInput;
    mount[axis] = rotation_from_vector(misalignment(axis, cal));
    n[axis] = mount[axis] * nominal_normal(axis, angle);
  }
  Vec3 g;
  if (gravity_a_from_normals(n[0], n[1], g) != Status::kOk) return Status::kInvalidInput;
  for (int axis = 0; axis < 2; ++axis)
    if (axis_columns(axis, reading, cal, mount[axis], n, g, out) != Status::kOk) return Status::kInvalidInput;
  return Status::kOk;
}

Status calibration_jacobian(const CalibrationGeometry& geo, const InclinometerCalibration& cal,
                            const GravitySolution& solution, CalibrationJacobian& out) {
  CalibrationJacobian j_a;
  if (inclinometer_jacobian(geo.mean_reading, cal, j_a) != Status::kOk) return Status::kInvalidInput;
  // lazyProduct: coefficient loops, never Eigen's blocked product (which may allocate).
  const Mat3 k_g = solve_sensitivity(solution) * geo.g_sum * geo.c_sa;
  out = k_g.lazyProduct(j_a);
  const Vec3& g = solution.g_f;
  out.col(kCalDt) = -geo.rotation_rate_rad_per_s * Vec3::UnitZ().cross(g);
  const GeoAngles ll = lat_lon_from_gravity_f(g);
  out.col(kCalDphi) = -c_ft_from_lat_lon(ll.lat_rad, ll.lon_rad).col(0);
  return Status::kOk;
}

Mat3 calibration_gravity_covariance(const CalibrationGeometry& geo, const InclinometerCalibration& cal,
                                    const GravitySolution& solution, const CalibrationCovariance& cov) {
  CalibrationJacobian j;
  if (!cov.present || calibration_jacobian(geo, cal, solution, j) != Status::kOk) return Mat3::Zero();
  const CalibrationJacobian jp = j.lazyProduct(cov.p);
  return jp.lazyProduct(j.transpose());
}

}  // namespace dss
