#pragma once
// The calibration's own uncertainty in a fix (docs/calibration.md, "Calibration uncertainty in
// fixes"): the fix covariance gains J_c P_c J_c^T, with P_c the covariance of the 14 calibration
// parameters (Table 1, in the order below) and J_c = d g_F* / d calibration at the fix's
// orientation and temperature. The calibration error is common to every frame of a pool, so the
// term is added once to the pooled covariance, at the pool's mean reading: it does not average
// down with the number of frames.
//
//   inclinometer parameters: d g_F* = K (sum_k G_k) C_SA d g_A   (K = solve_sensitivity, G_k of
//     eq. 46), with d g_A / d c differentiated stage by stage of the measurement model (eq. 56,
//     7, 53, 6: analytic; the tests hold it to central differences of the whole model);
//   dt: the stars turn about the body's axis, and g_F* with them: d g_F* / d dt = -w z_F x g_F*;
//   dphi: the reported latitude moves by dphi; its column is the equivalent tilt -north of g_F*
//     (d lat = -north . dg, covariance.hpp), so that the projection of eq. 49-52 carries it.
#include <array>
#include <string_view>

#include "core/elevation_solver.hpp"
#include "core/inclinometer_model.hpp"
#include "core/status.hpp"
#include "core/types.hpp"

namespace dss {

// Table 1's parameters in the calibration's vector order (docs/file-formats.md, "calibration_cov").
inline constexpr int kCalibrationParams = 14;
enum CalibrationParam : int {
  kCalRx1 = 0, kCalRx2, kCalRx3,  // r_x, rad
  kCalRy1, kCalRy2, kCalRy3,      // r_y, rad
  kCalDt,                         // dt, s
  kCalDphi,                       // dphi, rad
  kCalSx, kCalSy,                 // S
  kCalKSx, kCalKSy,               // K_S, per degC
  kCalKZx, kCalKZy,               // K_Z, rad per degC
};

// Names and units as dss calibrate writes them (docs/file-formats.md).
inline constexpr std::array<std::string_view, kCalibrationParams> kCalibrationParamNames = {
    "r_x1", "r_x2", "r_x3", "r_y1", "r_y2", "r_y3", "dt_s",
    "dphi_rad", "S_x", "S_y", "K_S_x", "K_S_y", "K_Z_x", "K_Z_y"};
inline constexpr std::array<std::string_view, kCalibrationParams> kCalibrationParamUnits = {
    "rad", "rad", "rad", "rad", "rad", "rad", "s", "rad", "", "", "1/deg C", "1/deg C",
    "rad/deg C", "rad/deg C"};

using CalibrationCovMatrix = Eigen::Matrix<double, kCalibrationParams, kCalibrationParams>;
using CalibrationJacobian = Eigen::Matrix<double, 3, kCalibrationParams>;

struct CalibrationCovariance {
  bool present = false;                                 // absent: the fix counts sensor noise only
  CalibrationCovMatrix p = CalibrationCovMatrix::Zero();  // parameter units squared
};

// Symmetric to 1e-9 of its largest diagonal element, finite, positive semi-definite (eigenvalues
// above -1e-9 of the largest). kInvalidInput otherwise.
Status calibration_cov_valid(const CalibrationCovMatrix& p);

// d g_A / d calibration at one reading: the 12 inclinometer columns (dt and dphi are zero).
// kInvalidInput when the reading is outside the model's domain.
Status inclinometer_jacobian(const InclinometerReading& reading, const InclinometerCalibration& cal,
                             CalibrationJacobian& out);

// Where a pooled fix was made, for its calibration term.
struct CalibrationGeometry {
  InclinometerReading mean_reading;  // the pool's mean raw reading (angles and temperature)
  Mat3 g_sum = Mat3::Zero();         // sum over the pool's stars of s_F s~_S^T (eq. 46's G_k)
  Mat3 c_sa = Mat3::Identity();
  double rotation_rate_rad_per_s = 0.0;  // the body's
};

// J_c of the solved pool. kInvalidInput when the mean reading is outside the model's domain.
Status calibration_jacobian(const CalibrationGeometry& geometry, const InclinometerCalibration& cal,
                            const GravitySolution& solution, CalibrationJacobian& out);

// J_c P_c J_c^T (dimensionless^2, as P of eq. 46); zero when `cov` is absent.
Mat3 calibration_gravity_covariance(const CalibrationGeometry& geometry,
                                    const InclinometerCalibration& cal,
                                    const GravitySolution& solution,
                                    const CalibrationCovariance& cov);

}  // namespace dss
