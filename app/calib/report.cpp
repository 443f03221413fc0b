#include "calib/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace dss::calib {

namespace {

void add(std::string& s, const char* f, ...) __attribute__((format(printf, 2, 3)));
void add(std::string& s, const char* f, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  s += buf;
}

// Display unit of each parameter: r and dphi in arcsec, K_Z in arcsec per degC, S in ppm of 1.
struct Display {
  const char* unit;
  double factor;
  double offset;
};

Display display_of(int j) {
  if (j <= kRy3 || j == kDphi) return {"arcsec", kArcsecPerRad, 0.0};
  if (j == kDt) return {"s", 1.0, 0.0};
  if (j == kSx || j == kSy) return {"ppm", 1e6, -1.0};
  if (j == kKSx || j == kKSy) return {"ppm/degC", 1e6, 0.0};
  return {"arcsec/degC", kArcsecPerRad, 0.0};
}

// Column headers are six wide: "site_lat" would lose its last letters.
std::string short_name(int column) {
  if (column == kSiteLatColumn) return "s.lat";
  if (column == kSiteLonColumn) return "s.lon";
  return column_name(column);
}

void metrics_line(std::string& s, const char* label, const MetricsSummary& m) {
  char sigma_t[32] = "undefined";
  if (std::isfinite(m.sigma_t_m)) std::snprintf(sigma_t, sizeof sigma_t, "%9.1f m", m.sigma_t_m);
  add(s, "  %-7s rms residual %8.2f arcsec   sigma_w %9.1f m   sigma_b %9.1f m   sigma_T %s"
         "   (noise alone: sigma_T %.1f m; %d fixes, %d orientations)\n",
      label, m.rms_residual_arcsec, m.sigma_w_m, m.sigma_b_m, sigma_t, m.predicted_sigma_t_m,
      m.n_fixes, m.n_orientations);
}

void site_lines(std::string& s, const CalibrationResult& r) {
  const Eigen::Matrix2d& c = r.site_cov_ne_m2;
  // The astronomic vertical (ellipsoid-normal latitude, before the deflection is taken off); the
  // JSON's "site" gives it in the body's own convention.
  add(s, "\nsite (fitted, no truth): astronomic lat %.7f deg  lon %.7f deg  1 sigma north %.1f m  east %.1f m"
         "  (correlation %+.2f)\n",
      r.site.lat_rad * kDegPerRad, r.site.lon_rad * kDegPerRad, std::sqrt(c(0, 0)),
      std::sqrt(c(1, 1)), c(0, 1) / std::sqrt(c(0, 0) * c(1, 1)));
}

}  // namespace

std::string format_report(const CalibrationResult& r) {
  std::string s;
  add(s, "DSS calibration: %d frames, %d stars (%d outliers rejected), %d passes, %d iterations\n",
      r.n_frames, r.n_stars, r.n_outliers, r.n_passes, r.n_iterations);
  add(s, "cost %.6g -> %.6g, reduced chi-square %.3f (1 when the noise model holds)\n\n",
      r.cost_initial, r.cost_final, r.chi2_reduced);
  add(s, "  %-9s %-12s %14s %14s %12s %12s  %s\n", "parameter", "unit", "start", "fitted",
      "1 sigma", "naive sigma", "");
  for (int j = 0; j < kNumParams; ++j) {
    const auto u = static_cast<std::size_t>(j);
    const Display d = display_of(j);
    const double st = (r.initial.x[u] + d.offset) * d.factor;
    const double ft = (r.fitted.x[u] + d.offset) * d.factor;
    bool unobs = false;
    for (const std::string& n : r.unobservable) unobs = unobs || n == kParamNames[u];
    if (r.fit[u]) {
      add(s, "  %-9s %-12s %14.4f %14.4f %12.4f %12.4f  %s\n", std::string(kParamNames[u]).c_str(),
          d.unit, st, ft, r.sigma[u] * d.factor, r.sigma_naive[u] * d.factor,
          unobs ? "UNOBSERVABLE" : "");
    } else {
      const bool unseen = std::find(r.held_unobservable.begin(), r.held_unobservable.end(),
                                    kParamNames[u]) != r.held_unobservable.end();
      add(s, "  %-9s %-12s %14.4f %14s %12s %12s  %s\n", std::string(kParamNames[u]).c_str(), d.unit,
          st, "(held)", "-", "-", unseen ? "UNOBSERVABLE without a known site" : "");
    }
  }
  if (r.site_fitted) site_lines(s, r);
  add(s, r.site_fitted ? "\nmetrics (per-frame fixes about the fitted site, eq. 58-60; sigma_T needs "
                         "truth):\n"
                       : "\nmetrics (per-frame fixes against the known site, eq. 58-60):\n");
  metrics_line(s, "before", r.before);
  metrics_line(s, "after", r.after);

  const Eigen::Index n = r.correlation.rows();
  add(s, "\ncorrelation of the fitted parameters:\n  %-9s", "");
  for (Eigen::Index b = 0; b < n; ++b) {
    add(s, " %6.6s", short_name(r.svd.params[static_cast<std::size_t>(b)]).c_str());
  }
  s += "\n";
  for (Eigen::Index a = 0; a < n; ++a) {
    add(s, "  %-9s", column_name(r.svd.params[static_cast<std::size_t>(a)]).c_str());
    for (Eigen::Index b = 0; b < n; ++b) add(s, " %+6.2f", r.correlation(a, b));
    s += "\n";
  }
  add(s, "\nsingular values of the calibration Jacobian (whitened, columns in prior units):\n  ");
  for (double v : r.svd.singular_values) add(s, "%.3g ", v);
  s += "\n";
  if (r.warnings.empty()) {
    s += "\nno warnings\n";
  } else {
    s += "\nwarnings:\n";
    for (const std::string& w : r.warnings) s += "  - " + w + "\n";
  }
  return s;
}

}  // namespace dss::calib
