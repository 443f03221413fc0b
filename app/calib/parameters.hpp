#pragma once
// The 14 calibration parameters of Table 1 as one vector, their names, the masks that choose
// which are fitted, and the conversion to the core's inclinometer calibration. The vector order
// is the order of kParamNames; every host tool and script uses these names.
#include <array>
#include <string>
#include <string_view>

#include "core/calibration_covariance.hpp"
#include "core/inclinometer_model.hpp"

namespace dss::calib {

inline constexpr int kNumParams = 14;

enum ParamIndex : int {
  kRx1 = 0, kRx2, kRx3,  // r_x, rad (eq. 53)
  kRy1, kRy2, kRy3,      // r_y, rad (eq. 53)
  kDt,                   // dt_s: true - stamped time, s (eq. 54)
  kDphi,                 // dphi_rad: reported lat = solved lat + dphi (eq. 55)
  kSx, kSy,              // S, dimensionless (eq. 56)
  kKSx, kKSy,            // K_S, per degC
  kKZx, kKZy,            // K_Z, rad per degC
};

// The flight code's calibration covariance uses the same vector (core/calibration_covariance.hpp).
static_assert(kNumParams == kCalibrationParams);
static_assert(int{kRx1} == int{kCalRx1} && int{kRy1} == int{kCalRy1} && int{kDt} == int{kCalDt} &&
              int{kDphi} == int{kCalDphi} && int{kSx} == int{kCalSx} && int{kKSx} == int{kCalKSx} &&
              int{kKZx} == int{kCalKZx} && int{kKZy} == int{kCalKZy});

// Their names and units (the flight code's list).
inline constexpr std::array<std::string_view, kNumParams> kParamNames = kCalibrationParamNames;
inline constexpr std::array<std::string_view, kNumParams> kParamUnits = kCalibrationParamUnits;

// A plausible size of each parameter's error before calibration (its prior scale). The
// observability analysis measures the Jacobian's columns in these units, so that a direction
// the data fix no better than this is called unobservable. r: 1e-3 rad (0.06 deg of sub-sensor
// misalignment); dt: 1 s; dphi: 1e-5 rad (2"); S: 1e-3; K_S: 5e-4 per degC; K_Z: 0.004 deg per
// degC (the thermal constant of the D801's data sheet, Table 2).
inline constexpr std::array<double, kNumParams> kPriorScale = {
    1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1.0, 1e-5, 1e-3, 1e-3, 5e-4, 5e-4,
    0.004 * kRadPerDeg, 0.004 * kRadPerDeg};

// The box the fit stays in: beyond it the model's physics means nothing (a sub-sensor turned by
// 3 deg, a scale off by 20 %, a clock off by a minute; inside the firmware's SET_CALIBRATION
// ranges, so that any result can be uploaded). A parameter that ends on the box is
// undetermined by the data, and reported so.
inline constexpr std::array<double, kNumParams> kValidityLow = {
    -0.05, -0.05, -0.05, -0.05, -0.05, -0.05, -60.0, -1e-3, 0.8, 0.8, -0.01, -0.01, -1e-3, -1e-3};
inline constexpr std::array<double, kNumParams> kValidityHigh = {
    0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 60.0, 1e-3, 1.2, 1.2, 0.01, 0.01, 1e-3, 1e-3};

struct CalibrationParams {
  std::array<double, kNumParams> x{0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0};
  double t_cal_c = 20.0;  // reference temperature of eq. 56 (never fitted)

  // The inclinometer part, for dss::gravity_a_from_reading.
  InclinometerCalibration inclinometer() const;
  static CalibrationParams from_inclinometer(const InclinometerCalibration& cal, double dt_s,
                                             double dphi_rad);
};

// Which parameters are fitted (true) and which are held at their starting values.
using ParamMask = std::array<bool, kNumParams>;

inline ParamMask all_params() {
  ParamMask m;
  m.fill(true);
  return m;
}

// The inclination-dependent set that is unobservable on level (articulate) data (Table 5).
ParamMask level_unobservable_params();

// Parses a comma-separated list of parameter names, with the group names r_x, r_y, S, K_S, K_Z
// standing for all their components. Returns false (and the offending name in `error`) for an
// unknown name or an empty list; `out` is untouched on failure.
bool parse_param_list(std::string_view list, ParamMask& out, std::string& error);

// "--fit LIST" gives the mask directly; "--omit LIST" its complement.
ParamMask complement(const ParamMask& m);

int count_fitted(const ParamMask& m);

}  // namespace dss::calib
