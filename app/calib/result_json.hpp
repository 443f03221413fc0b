#pragma once
// The calibration's output as JSON: `calibration` is exactly the configuration object of
// docs/file-formats.md (paste it into a configuration), `sigma` the same structure holding 1-sigma
// uncertainties (0 for parameters not fitted), `metrics` before/after (eq. 58-60), `svd` the
// observability analysis (eq. 61-62), plus the fit's bookkeeping and warnings.
#include <nlohmann/json.hpp>

#include "calib/calibrate.hpp"

namespace dss::calib {

// The §4 calibration object for a parameter vector.
nlohmann::ordered_json calibration_to_json(const CalibrationParams& p);

// The same structure for per-parameter values (sigma); T_cal_c is 0 (never fitted).
nlohmann::ordered_json sigma_to_json(const std::array<double, kNumParams>& sigma);

// The free-site fit's site (Campaign::site convention): lat_deg, lon_deg, h_m,
// cov_north_east_m2 (2x2, m^2), sigma_north_m, sigma_east_m, held_unobservable.
nlohmann::ordered_json site_to_json(const CalibrationResult& r);

nlohmann::ordered_json metrics_to_json(const MetricsSummary& m);

// "calibration_cov": {"names", "units", "matrix"}: the 14 x 14 joint covariance in kParamNames
// order (CalibrationResult::calibration_cov), as the configuration reads it back.
nlohmann::ordered_json calibration_cov_to_json(const CalibrationResult& r);

// The whole result: calibration, sigma, site (free-site fit only), metrics, svd, fit,
// correlation, covariance (the fitted columns of svd.names, parameter units, site in rad),
// calibration_cov (all 14 parameters), unobservable, coupled, warnings.
nlohmann::ordered_json result_to_json(const CalibrationResult& r);

}  // namespace dss::calib
