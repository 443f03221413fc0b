#include "core/calibration_covariance.hpp"

#include <cmath>

#include "core/covariance.hpp"
#include "core/frames.hpp"

namespace dss {

namespace {

// Relative tolerance of the symmetry and semi-definiteness checks (printed values round).
constexpr double kCovTolerance = 1e-9;
// Central-difference step of the inclinometer parameters (rad, dimensionless, per degC,
// rad per degC alike): truncation ~h^2, rounding ~1e-16 / h, both far below 1e-6 relative.
constexpr double kStep = 1e-7;

// The inclinometer columns of Table 1's vector and the field of InclinometerCalibration each
// one moves.
double* field(InclinometerCalibration& c, int column) {
  switch (column) {
    case kCalRx1: case kCalRx2: case kCalRx3: return &c.r_x_rad(column - kCalRx1);
    case kCalRy1: case kCalRy2: case kCalRy3: return &c.r_y_rad(column - kCalRy1);
    case kCalSx: case kCalSy: return &c.scale[column - kCalSx];
    case kCalKSx: case kCalKSy: return &c.k_scale_per_c[column - kCalKSx];
    case kCalKZx: case kCalKZy: return &c.k_zero_rad_per_c[column - kCalKZx];
    default: return nullptr;
  }
}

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
  for (int column = 0; column < kCalibrationParams; ++column) {
    InclinometerCalibration plus = cal, minus = cal;
    double* up = field(plus, column);
    if (!up) continue;  // dt, dphi
    *up += kStep;
    *field(minus, column) -= kStep;
    Vec3 g_plus, g_minus;
    if (gravity_a_from_reading(reading, plus, g_plus) != Status::kOk ||
        gravity_a_from_reading(reading, minus, g_minus) != Status::kOk)
      return Status::kInvalidInput;
    out.col(column) = (g_plus - g_minus) / (2.0 * kStep);
  }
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
