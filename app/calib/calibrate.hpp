#pragma once
// The calibration of paper §3-4: minimise the elevation residuals (eq. 16) at a known site over
// every frame of every orientation, for the parameters of Table 1 that the mask selects.
//
// Noise model: in frame k, star i's residual carries its own star error and the frame's
// inclinometer error, which every star of the frame shares. Its covariance is
//   R_k = diag(sigma_s^2 (1 - (s_i.g)^2)) + sigma_g^2 S_k (I - g g^T) S_k^T     (cf. eq. 39, 47)
// with S_k the frame's measured star rows and g = g~_S. Each frame's residuals are whitened by
// R_k^-1/2 (a per-frame error model, generalised least squares), so the fit weights frames
// correctly and the covariance (J^T J)^-1 s^2 of the whitened problem accounts for the shared
// error; a naive per-star J^T J s^2 underestimates it (test_calibrate proves both by Monte
// Carlo). Outlier stars are gated on their standardised residual against a robust (MAD) scale
// and the fit repeated until the inlier set settles.
//
// Without a known site (docs/calibration.md, "Calibration without a known site") the site's
// latitude and longitude join the unknowns: many orientations at one fixed site pin the
// orientation-dependent parameters (r_x, r_y, S, K_S, K_Z) by making the fixes agree with each
// other, while dt and dphi only move the whole site and are held at their configured values.
// Held parameters with a prior sigma pass it on to the fitted ones (and the site) through the
// fit's linear sensitivity to them.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "calib/campaign.hpp"
#include "calib/parameters.hpp"

namespace dss::calib {

struct CalibrationOptions {
  ParamMask fit = all_params();
  int max_iterations = 200;
  double gate_sigma = 5.0;      // outlier gate in robust standard deviations
  int max_gate_passes = 5;
  double unobservable_ratio = 1.0;  // flag when sigma exceeds this many prior scales
  double coupling_limit = 0.95;     // flag |correlation| above this
  // Fit the site's latitude and longitude too (campaign.site is then only the starting point);
  // dt and dphi are held whatever `fit` says, since without truth the data cannot see them.
  bool fit_site = false;
  // 1 sigma of each held parameter's configured value (0: exact). Passed on to the fitted
  // parameters' and the site's covariance; fitted parameters ignore it.
  std::array<double, kNumParams> held_prior_sigma{};
  std::function<void(std::string_view)> progress;  // one line at a time (no newline)
};

struct MetricsSummary {
  double rms_residual_arcsec = 0.0;  // RMS of delta-eps_i = -e_i / cos(eps_i) at the known site
  double sigma_w_m = 0.0, sigma_b_m = 0.0, sigma_t_m = 0.0;  // eq. 58-60 of per-frame fixes
  double predicted_sigma_t_m = 0.0;  // what the covariance model predicts for the noise alone
  int n_fixes = 0;
  int n_orientations = 0;
  int n_failed_fixes = 0;
};

// The fit's unknowns beyond the 14 parameters: the site's latitude and longitude (free-site fit).
// Column ids in Observability::params: 0..13 the parameters, then these two.
inline constexpr int kSiteLatColumn = kNumParams;
inline constexpr int kSiteLonColumn = kNumParams + 1;
// Prior scale of a site coordinate: 1e-4 rad (about 640 m), a site known no better than this
// from the campaign is called unobservable.
inline constexpr double kSitePriorScaleRad = 1e-4;
std::string column_name(int column);   // "r_x1" ... "K_Z_y", "site_lat", "site_lon"
double column_scale(int column);       // kPriorScale or kSitePriorScaleRad

// SVD of the calibration Jacobian (eq. 61-62) over the fitted parameters. Rows of the Jacobian
// are the whitened residuals; column j is measured in units of kPriorScale[j], so a singular
// value s means the combination v (a row of vt) is known to 1/s of its prior size.
struct Observability {
  std::vector<int> params;              // parameter index of each column
  std::vector<double> singular_values;  // falling
  Eigen::MatrixXd vt;                   // one row per singular value, one column per param
};

struct CalibrationResult {
  CalibrationParams initial;
  CalibrationParams fitted;
  ParamMask fit{};
  std::array<double, kNumParams> sigma{};           // 1 sigma, per-frame error model; 0 if not fitted
  std::array<double, kNumParams> sigma_naive{};     // per-star J^T J s^2 (for comparison only)
  std::array<double, kNumParams> sigma_sandwich{};  // cluster-robust over frames (cross-check)
  // Over the fitted columns (svd.params order: fitted parameters, then the site if fitted), in
  // parameter units (site in rad); includes what held parameters' prior sigmas pass on.
  Eigen::MatrixXd covariance;
  Eigen::MatrixXd correlation;   // same columns
  // The 14 parameters' joint covariance in kParamNames order (parameter units): fitted ones as
  // `covariance`, held ones their prior variance (0 without a prior), and the cross-terms the
  // fit's linear response to the held values gives (S P_h and S P_h S^T). What a fix made with
  // this calibration adds to its covariance (docs/calibration.md).
  Eigen::Matrix<double, kNumParams, kNumParams> calibration_cov =
      Eigen::Matrix<double, kNumParams, kNumParams>::Zero();
  // Why calibration_cov is no usable covariance (empty: it is), e.g. an unobservable parameter's
  // variance beyond its firmware range; the output then leaves it out and says so.
  std::string calibration_cov_error;
  Observability svd;
  MetricsSummary before, after;
  double cost_initial = 0.0;     // 1/2 sum of whitened residuals squared, inlier stars
  double cost_final = 0.0;
  double chi2_reduced = 0.0;     // 2 cost / (m - n): ~1 when the noise model is right
  int n_frames = 0, n_stars = 0, n_outliers = 0, n_iterations = 0, n_passes = 0;
  double solve_seconds = 0.0;            // all passes
  double last_pass_solve_seconds = 0.0;  // the final pass (the inlier problem) alone
  std::vector<std::string> unobservable;                     // parameter names
  std::vector<std::pair<std::string, std::string>> coupled;  // strongly correlated pairs
  std::vector<std::string> warnings;                         // readable sentences
  std::vector<std::vector<bool>> inlier;                     // per frame, per star
  // Free-site fit: the estimated site (same convention as Campaign::site) and its covariance.
  bool site_fitted = false;
  CalSite site;
  Eigen::Matrix2d site_cov_rad2 = Eigen::Matrix2d::Zero();  // (lat, lon)
  Eigen::Matrix2d site_cov_ne_m2 = Eigen::Matrix2d::Zero();  // (north, east) on the ellipsoid
  std::vector<std::string> held_unobservable;  // held because the fit cannot see them (dt, dphi)
};

// Fits `campaign` starting from `start`. Returns false with a reason in `error` (no usable
// frames, nothing to fit, non-finite input, solver failure); `out` is then untouched.
bool calibrate(const Campaign& campaign, const CalibrationParams& start,
               const CalibrationOptions& options, CalibrationResult& out, std::string& error);

// A starting site for the free-site fit: the median of the per-frame fixes with `params` (same
// convention as Campaign::site). False when no frame gives a fix.
bool estimate_site(const Campaign& campaign, const CalibrationParams& params, CalSite& out);

// Per-frame fixes with `params` applied (the core's inclinometer model and elevation solve,
// reported latitude = solved + dphi) and their metrics against the known site. `inlier` (per
// frame, per star; empty = all) chooses the stars.
MetricsSummary evaluate_metrics(const Campaign& campaign, const CalibrationParams& params,
                                const std::vector<std::vector<bool>>& inlier = {});

// Raw residuals e_i of every star (frame by frame), for diagnostics and tests.
std::vector<double> campaign_residuals(const Campaign& campaign, const CalibrationParams& params);

}  // namespace dss::calib
