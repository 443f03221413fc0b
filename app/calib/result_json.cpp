#include "calib/result_json.hpp"

#include <cmath>

namespace dss::calib {

using nlohmann::ordered_json;

namespace {

ordered_json object_from(const std::array<double, kNumParams>& v, double t_cal_c) {
  ordered_json j;
  j["r_x"] = {v[kRx1], v[kRx2], v[kRx3]};
  j["r_y"] = {v[kRy1], v[kRy2], v[kRy3]};
  j["dt_s"] = v[kDt];
  j["dphi_rad"] = v[kDphi];
  j["S"] = {v[kSx], v[kSy]};
  j["K_S"] = {v[kKSx], v[kKSy]};
  j["K_Z"] = {v[kKZx], v[kKZy]};
  j["T_cal_c"] = t_cal_c;
  return j;
}

}  // namespace

ordered_json site_to_json(const CalibrationResult& r) {
  ordered_json j;
  j["lat_deg"] = r.site.lat_rad * kDegPerRad;
  j["lon_deg"] = r.site.lon_rad * kDegPerRad;
  j["h_m"] = r.site.h_m;
  const Eigen::Matrix2d& c = r.site_cov_ne_m2;
  j["cov_north_east_m2"] = {{c(0, 0), c(0, 1)}, {c(1, 0), c(1, 1)}};
  j["sigma_north_m"] = std::sqrt(c(0, 0));
  j["sigma_east_m"] = std::sqrt(c(1, 1));
  j["held_unobservable"] = r.held_unobservable;
  return j;
}

ordered_json calibration_to_json(const CalibrationParams& p) { return object_from(p.x, p.t_cal_c); }

ordered_json sigma_to_json(const std::array<double, kNumParams>& sigma) {
  return object_from(sigma, 0.0);
}

ordered_json metrics_to_json(const MetricsSummary& m) {
  ordered_json j;
  j["rms_residual_arcsec"] = m.rms_residual_arcsec;
  j["sigma_w_m"] = m.sigma_w_m;
  j["sigma_b_m"] = m.sigma_b_m;
  if (std::isfinite(m.sigma_t_m)) {
    j["sigma_T_m"] = m.sigma_t_m;
  } else {
    j["sigma_T_m"] = nullptr;
    j["sigma_T_undefined"] = "no truth: the site is estimated from these fixes, so their error "
                             "about the true site cannot be measured";
  }
  j["predicted_sigma_T_m"] = m.predicted_sigma_t_m;
  j["n_fixes"] = m.n_fixes;
  j["n_orientations"] = m.n_orientations;
  j["n_failed_fixes"] = m.n_failed_fixes;
  return j;
}

// A matrix as a JSON array of its rows.
template <class Matrix>
ordered_json rows_of(const Matrix& m) {
  ordered_json rows = ordered_json::array();
  for (Eigen::Index a = 0; a < m.rows(); ++a) {
    ordered_json row = ordered_json::array();
    for (Eigen::Index b = 0; b < m.cols(); ++b) row.push_back(m(a, b));
    rows.push_back(row);
  }
  return rows;
}

ordered_json calibration_cov_to_json(const CalibrationResult& r) {
  ordered_json j;
  ordered_json names = ordered_json::array(), units = ordered_json::array();
  for (int a = 0; a < kNumParams; ++a) {
    names.push_back(kParamNames[static_cast<std::size_t>(a)]);
    units.push_back(kParamUnits[static_cast<std::size_t>(a)]);
  }
  j["names"] = names;
  j["units"] = units;
  j["matrix"] = rows_of(r.calibration_cov);
  return j;
}

ordered_json result_to_json(const CalibrationResult& r) {
  ordered_json j;
  j["calibration"] = calibration_to_json(r.fitted);
  j["sigma"] = sigma_to_json(r.sigma);
  if (r.site_fitted) j["site"] = site_to_json(r);
  j["metrics"]["before"] = metrics_to_json(r.before);
  j["metrics"]["after"] = metrics_to_json(r.after);

  ordered_json names = ordered_json::array(), prior = ordered_json::array();
  for (int p : r.svd.params) {
    names.push_back(column_name(p));
    prior.push_back(column_scale(p));
  }
  j["svd"]["names"] = names;
  j["svd"]["singular_values"] = r.svd.singular_values;
  j["svd"]["vt"] = rows_of(r.svd.vt);
  j["svd"]["column_scale"] = prior;

  ordered_json fit;
  fit["names"] = names;
  fit["n_frames"] = r.n_frames;
  fit["n_stars"] = r.n_stars;
  fit["n_outliers"] = r.n_outliers;
  fit["passes"] = r.n_passes;
  fit["iterations"] = r.n_iterations;
  fit["cost_initial"] = r.cost_initial;
  fit["cost_final"] = r.cost_final;
  fit["chi2_reduced"] = r.chi2_reduced;
  fit["solve_seconds"] = r.solve_seconds;
  fit["last_pass_solve_seconds"] = r.last_pass_solve_seconds;
  fit["initial"] = calibration_to_json(r.initial);
  fit["sigma_naive"] = sigma_to_json(r.sigma_naive);
  fit["sigma_sandwich"] = sigma_to_json(r.sigma_sandwich);
  j["fit"] = fit;

  j["correlation"]["names"] = names;
  j["correlation"]["matrix"] = rows_of(r.correlation);
  j["covariance"]["names"] = names;
  j["covariance"]["matrix"] = rows_of(r.covariance);
  if (r.calibration_cov_error.empty()) j["calibration_cov"] = calibration_cov_to_json(r);
  j["unobservable"] = r.unobservable;
  ordered_json coupled = ordered_json::array();
  for (const auto& [a, b] : r.coupled) coupled.push_back({a, b});
  j["coupled"] = coupled;
  j["warnings"] = r.warnings;
  return j;
}

}  // namespace dss::calib
