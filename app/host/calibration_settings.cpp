#include "host/calibration_settings.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "protocol/calibration_cov_config.hpp"

namespace dss::host {

namespace {

constexpr const char* kFieldNames[] = {"r_x[0]", "r_x[1]", "r_x[2]", "r_y[0]", "r_y[1]",
                                       "r_y[2]", "dt_s",   "dphi_rad", "S[0]", "S[1]",
                                       "K_S[0]", "K_S[1]", "K_Z[0]", "K_Z[1]", "T_cal_c"};
constexpr int kFieldCount = static_cast<int>(sizeof kFieldNames / sizeof kFieldNames[0]);

// Walks the group's field list (visit_fields) and keeps the first field outside its range.
class RangeCheck {
 public:
  void f64(double& x, double lo, double hi) {
    if (bad_ < 0 && !(x >= lo && x <= hi)) {
      bad_ = index_;
      value_ = x, lo_ = lo, hi_ = hi;
    }
    ++index_;
  }
  void u8(std::uint8_t&, std::uint8_t, std::uint8_t) { ++index_; }
  void u32(std::uint32_t&, std::uint32_t, std::uint32_t) { ++index_; }

  std::string error() const {
    if (bad_ < 0) return "";
    char buf[160];
    std::snprintf(buf, sizeof buf, "calibration.%s = %.17g is %s the firmware's range [%g, %g]",
                  calibration_field_name(bad_), value_,
                  std::isfinite(value_) ? "outside" : "not a finite number, outside", lo_, hi_);
    return buf;
  }

 private:
  int index_ = 0, bad_ = -1;
  double value_ = 0.0, lo_ = 0.0, hi_ = 0.0;
};

}  // namespace

protocol::CalibrationSettings calibration_settings(const Config& c) {
  protocol::CalibrationSettings s;
  for (int i = 0; i < 3; ++i) {
    s.r_x_rad[i] = c.incl.r_x_rad(i);
    s.r_y_rad[i] = c.incl.r_y_rad(i);
  }
  s.dt_s = c.dt_s;
  s.dphi_rad = c.dphi_rad;
  for (int i = 0; i < 2; ++i) {
    s.scale[i] = c.incl.scale[i];
    s.k_scale_per_c[i] = c.incl.k_scale_per_c[i];
    s.k_zero_rad_per_c[i] = c.incl.k_zero_rad_per_c[i];
  }
  s.t_cal_c = c.incl.t_cal_c;
  return s;
}

const char* calibration_field_name(int i) { return i >= 0 && i < kFieldCount ? kFieldNames[i] : "?"; }

std::string calibration_range_error(const protocol::CalibrationSettings& s) {
  protocol::CalibrationSettings copy = s;
  RangeCheck check;
  protocol::visit_fields(copy, check);
  return check.error();
}

}  // namespace dss::host

namespace dss::host {

namespace {

std::string param_name(int i) { return std::string(kCalibrationParamNames[static_cast<std::size_t>(i)]); }

std::string pair_defect(const CalibrationCovMatrix& p) {
  for (int i = 0; i < kCalibrationParams; ++i) {
    for (int j = i + 1; j < kCalibrationParams; ++j) {
      const double scale = std::sqrt(p(i, i) * p(j, j));
      if (std::fabs(p(i, j) - p(j, i)) > 1e-9 * scale)
        return "calibration_cov.matrix is not symmetric: (" + param_name(i) + ", " + param_name(j) +
               ") differs from (" + param_name(j) + ", " + param_name(i) + ")";
      if (std::fabs(p(i, j)) > (1.0 + 1e-9) * scale)
        return "calibration_cov.matrix: the correlation of " + param_name(i) + " and " + param_name(j) +
               " is beyond 1 (a zero variance allows no covariance)";
    }
  }
  return "";
}

}  // namespace

std::string calibration_cov_error(const CalibrationCovMatrix& p) {
  if (!p.allFinite()) return "calibration_cov.matrix must be finite";
  for (int i = 0; i < kCalibrationParams; ++i) {
    const double half = protocol::kCalibrationHalfRanges.half[i];  // SET_CALIBRATION's ranges
    if (p(i, i) >= 0.0 && p(i, i) <= half * half) continue;
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "calibration_cov.matrix: the variance of %s (%.6g %s^2) is negative or beyond its "
                  "firmware half-range squared (%.6g): check the units",
                  param_name(i).c_str(), p(i, i),
                  std::string(kCalibrationParamUnits[static_cast<std::size_t>(i)]).c_str(), half * half);
    return buf;
  }
  if (std::string why = pair_defect(p); !why.empty()) return why;
  if (calibration_cov_valid(p) != Status::kOk) return "calibration_cov.matrix is not positive semi-definite";
  return "";
}

namespace {

// Cholesky factor of a positive semi-definite correlation matrix (unit or zero diagonal): a
// pivot that vanishes (a zero variance, or a parameter fixed by the others) leaves its column 0.
CalibrationCovMatrix semidefinite_cholesky(const CalibrationCovMatrix& r) {
  constexpr double kZeroPivot = 1e-12;
  CalibrationCovMatrix l = CalibrationCovMatrix::Zero();
  for (int j = 0; j < kCalibrationParams; ++j) {
    const double d = r(j, j) - l.row(j).head(j).squaredNorm();
    if (d <= kZeroPivot) continue;
    l(j, j) = std::sqrt(d);
    for (int i = j + 1; i < kCalibrationParams; ++i)
      l(i, j) = (r(i, j) - l.row(i).head(j).dot(l.row(j).head(j))) / l(j, j);
  }
  return l;
}

}  // namespace

std::string calibration_cov_factor(const CalibrationCovMatrix& p, protocol::CalibrationCovSettings& out,
                                   double& max_error) {
  const Eigen::Matrix<double, kCalibrationParams, 1> sd = p.diagonal().cwiseMax(0.0).cwiseSqrt();
  const Eigen::Matrix<double, kCalibrationParams, 1> inv =
      sd.unaryExpr([](double x) { return x > 0.0 ? 1.0 / x : 0.0; });
  const CalibrationCovMatrix l = sd.asDiagonal() * semidefinite_cholesky(inv.asDiagonal() * p * inv.asDiagonal());
  protocol::CalibrationCovSettings f;
  f.present = 1;
  for (int i = 0; i < kCalibrationParams; ++i)
    for (int j = 0; j <= i; ++j) f.factor[protocol::cov_factor_index(i, j)] = static_cast<float>(l(i, j));
  const CalibrationCovMatrix back = protocol::calibration_cov_of(f).p;
  max_error = 0.0;
  for (int i = 0; i < kCalibrationParams; ++i)
    for (int j = 0; j < kCalibrationParams; ++j)
      if (const double scale = sd(i) * sd(j); scale > 0.0)
        max_error = std::max(max_error, std::fabs(back(i, j) - p(i, j)) / scale);
  std::uint8_t bytes[protocol::encoded_size<protocol::CalibrationCovSettings>()];
  protocol::CalibrationCovSettings parsed;
  if (!protocol::read_calibration_cov(bytes, protocol::write_calibration_cov(f, bytes, sizeof bytes), parsed))
    return "calibration_cov.matrix: a float entry of its factor lies beyond the firmware's range (a variance "
           "at its half-range squared rounds past it)";
  if (max_error > 1e-6) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "calibration_cov.matrix: its float factor reproduces it only to %.3g of its standard "
                  "deviations (1e-6 needed): not positive semi-definite enough to send", max_error);
    return buf;
  }
  out = f;
  return "";
}

}  // namespace dss::host
