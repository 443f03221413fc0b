#include "calib/calibrate.hpp"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>

#include "calib/residual_model.hpp"
#include "core/elevation_solver.hpp"
#include "core/frames.hpp"
#include "core/metrics.hpp"
#include "core/star_batch.hpp"
#include "host/calibration_settings.hpp"

namespace dss::calib {

namespace {

// Lowest noise figure used for weighting: a configuration with zero noise still gives a
// well-posed (if arbitrary-scale) weighting.
constexpr double kMinSigmaRad = 1e-3 * kRadPerArcsec;

struct NoiseSigmas {
  double star_rad;
  double incl_rad;
};

NoiseSigmas sigmas_of(const CalSetup& setup) {
  return {std::fmax(setup.noise.sigma_star_rad, kMinSigmaRad),
          std::fmax(setup.noise.sigma_incl_rad, kMinSigmaRad)};
}

bool finite_unit(const Vec3& v) { return v.allFinite() && std::fabs(v.norm() - 1.0) < 1e-6; }

// The stars of `f` kept by `keep` (empty = all).
CalFrame subset(const CalFrame& f, const std::vector<bool>& keep) {
  CalFrame out = f;
  if (keep.empty()) return out;
  out.stars.clear();
  for (std::size_t i = 0; i < f.stars.size(); ++i) {
    if (keep[i]) out.stars.push_back(f.stars[i]);
  }
  return out;
}

// R_k of the header: star term on the diagonal, the shared inclinometer term everywhere.
Eigen::MatrixXd frame_covariance(const CalFrame& f, const Vec3& g_s, const NoiseSigmas& ns) {
  const int n = static_cast<int>(f.stars.size());
  Eigen::MatrixXd s(n, 3);
  for (int i = 0; i < n; ++i) s.row(i) = f.stars[static_cast<std::size_t>(i)].s_s.transpose();
  const Mat3 proj = Mat3::Identity() - g_s * g_s.transpose();
  Eigen::MatrixXd r = ns.incl_rad * ns.incl_rad * (s * proj * s.transpose());
  for (int i = 0; i < n; ++i) {
    const double sg = s.row(i).dot(g_s.transpose());
    r(i, i) += ns.star_rad * ns.star_rad * std::fmax(1.0 - sg * sg, 1e-12);
  }
  return r;
}

// Per-star variance of e_i under the same model: (sigma_s^2 + sigma_g^2)(1 - (s.g)^2).
double star_variance(const Vec3& s_s, const Vec3& g_s, const NoiseSigmas& ns) {
  const double sg = s_s.dot(g_s);
  return (ns.star_rad * ns.star_rad + ns.incl_rad * ns.incl_rad) * std::fmax(1.0 - sg * sg, 1e-12);
}

struct FrameCost {
  CalFrame frame;
  CalSetup setup;
  double t_cal_c;
  Eigen::MatrixXd linv;  // R_k^-1/2 as the inverse Cholesky factor (lower triangular)
  Eigen::MatrixXd l;     // the Cholesky factor itself

  // p: the 14 parameters; site: {lat, lon} (a constant block when the site is known).
  template <typename T>
  bool operator()(const T* p, const T* site, T* out) const {
    const std::size_t n = frame.stars.size();
    std::vector<T> e(n);
    frame_residuals_t(frame, site, setup, t_cal_c, p, e.data());
    for (std::size_t j = 0; j < n; ++j) {
      T acc = T(0.0);
      for (std::size_t i = 0; i <= j; ++i) {
        acc += linv(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i)) * e[i];
      }
      out[j] = acc;
    }
    return true;
  }
};

using FrameCostFunction = ceres::AutoDiffCostFunction<FrameCost, ceres::DYNAMIC, kNumParams, 2>;

struct PreparedFrame {
  std::size_t source;  // index in campaign.frames
  Vec3 g_s;            // measured gravity in F_S at the starting calibration (for weights)
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
  }
  return m;
}

void say(const CalibrationOptions& o, const std::string& s) {
  if (o.progress) o.progress(s);
}

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

// The unknowns of one fit: the 14-vector (fitted subset chosen by `fit`) and the site.
struct FitState {
  std::array<double, kNumParams> x{};
  double site[2] = {0.0, 0.0};  // lat, lon (rad)
  ParamMask fit{};
  bool fit_site = false;
  double t_cal_c = 20.0;
};

// The columns of the Jacobian: fitted parameters in index order, then the site.
std::vector<int> fitted_columns(const FitState& s) {
  std::vector<int> cols;
  for (int j = 0; j < kNumParams; ++j) {
    if (s.fit[static_cast<std::size_t>(j)]) cols.push_back(j);
  }
  if (s.fit_site) {
    cols.push_back(kSiteLatColumn);
    cols.push_back(kSiteLonColumn);
  }
  return cols;
}

std::vector<int> held_columns_with_prior(const FitState& s, const CalibrationOptions& o) {
  std::vector<int> cols;
  for (int j = 0; j < kNumParams; ++j) {
    const auto u = static_cast<std::size_t>(j);
    if (!s.fit[u] && o.held_prior_sigma[u] > 0.0) cols.push_back(j);
  }
  return cols;
}

// ---- stage 1: inputs and frames -------------------------------------------------------------

bool check_inputs(const Campaign& c, const CalibrationParams& start, const CalibrationOptions& o,
                  std::string& error) {
  if (count_fitted(o.fit) == 0) {
    error = "no parameter is selected for fitting";
    return false;
  }
  for (double v : start.x) {
    if (!std::isfinite(v)) {
      error = "the starting calibration is not finite";
      return false;
    }
  }
  if (!c.setup.c_sa.allFinite() || !std::isfinite(c.site.lat_rad) || !std::isfinite(c.site.lon_rad)) {
    error = "the site or C_SA is not finite";
    return false;
  }
  return true;
}

// Frames the model can use: a valid reading, finite unit vectors, at least one star.
std::vector<PreparedFrame> prepare_frames(const Campaign& c, const CalibrationParams& start,
                                          int& n_skipped) {
  const InclinometerCalibration ical0 = start.inclinometer();
  std::vector<PreparedFrame> frames;
  n_skipped = 0;
  for (std::size_t k = 0; k < c.frames.size(); ++k) {
    const CalFrame& f = c.frames[k];
    Vec3 g_a;
    bool ok = !f.stars.empty() && finite_unit(f.cip_f) &&
              gravity_a_from_reading(f.incl, ical0, g_a) == Status::kOk;
    for (const CalStar& s : f.stars) ok = ok && finite_unit(s.s_s) && finite_unit(s.s_f);
    if (!ok) {
      ++n_skipped;
      continue;
    }
    frames.push_back({k, c.setup.c_sa * g_a});
  }
  return frames;
}

// ---- stage 2: the problem -------------------------------------------------------------------

struct FitProblem {
  std::unique_ptr<ceres::Problem> problem;
  std::vector<FrameCost*> costs;  // owned by `problem`
  int m = 0;                      // residuals (inlier stars)
};

void bound_unknowns(const FitState& st, std::array<double, kNumParams>& x, double* site,
                    ceres::Problem& problem) {
  std::vector<int> constant;
  for (int j = 0; j < kNumParams; ++j) {
    if (!st.fit[static_cast<std::size_t>(j)]) constant.push_back(j);
  }
  if (!constant.empty()) problem.SetManifold(x.data(), new ceres::SubsetManifold(kNumParams, constant));
  for (int j = 0; j < kNumParams; ++j) {
    const auto u = static_cast<std::size_t>(j);
    if (!st.fit[u]) continue;
    problem.SetParameterLowerBound(x.data(), j, kValidityLow[u]);
    problem.SetParameterUpperBound(x.data(), j, kValidityHigh[u]);
  }
  if (!st.fit_site) {
    problem.SetParameterBlockConstant(site);
  } else {
    problem.SetParameterLowerBound(site, 0, -0.5 * kPi);
    problem.SetParameterUpperBound(site, 0, 0.5 * kPi);
  }
}

FitProblem build_problem(const Campaign& c, const std::vector<PreparedFrame>& frames,
                         const std::vector<std::vector<bool>>& inlier, const NoiseSigmas& ns,
                         FitState& st) {
  FitProblem fp;
  fp.problem = std::make_unique<ceres::Problem>();
  fp.problem->AddParameterBlock(st.x.data(), kNumParams);
  fp.problem->AddParameterBlock(st.site, 2);
  bound_unknowns(st, st.x, st.site, *fp.problem);
  for (const PreparedFrame& pf : frames) {
    auto fc = std::make_unique<FrameCost>();
    fc->frame = subset(c.frames[pf.source], inlier[pf.source]);
    if (fc->frame.stars.empty()) continue;
    fc->setup = c.setup;
    fc->t_cal_c = st.t_cal_c;
    const Eigen::MatrixXd cov = frame_covariance(fc->frame, pf.g_s, ns);
    const Eigen::LLT<Eigen::MatrixXd> llt(cov);
    if (llt.info() != Eigen::Success) continue;
    fc->l = llt.matrixL();
    const Eigen::Index n = cov.rows();
    fc->linv = llt.matrixL().solve(Eigen::MatrixXd::Identity(n, n));
    const int nres = static_cast<int>(fc->frame.stars.size());
    fp.m += nres;
    fp.costs.push_back(fc.get());
    fp.problem->AddResidualBlock(new FrameCostFunction(fc.release(), nres), nullptr, st.x.data(),
                                 st.site);
  }
  return fp;
}

bool solve_problem(ceres::Problem& problem, const CalibrationOptions& o, ceres::Solver::Summary& summary,
                   double& seconds) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-16;
  so.parameter_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  const auto t0 = std::chrono::steady_clock::now();
  ceres::Solve(so, &problem, &summary);
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary.IsSolutionUsable();
}

// ---- stage 3: outlier gate ------------------------------------------------------------------

struct GateOutcome {
  bool changed = false;
  int n_out = 0;
  double threshold = 0.0;  // in standardised units
};

// Standardised residuals of every star against a robust (MAD) scale; updates `inlier`.
GateOutcome gate_outliers(const Campaign& c, const std::vector<PreparedFrame>& frames,
                          const FitState& st, const NoiseSigmas& ns, double gate_sigma,
                          std::vector<std::vector<bool>>& inlier) {
  std::vector<double> z;
  std::vector<std::pair<std::size_t, std::size_t>> where;
  for (const PreparedFrame& pf : frames) {
    const CalFrame& f = c.frames[pf.source];
    std::vector<double> e(f.stars.size());
    frame_residuals_t(f, st.site, c.setup, st.t_cal_c, st.x.data(), e.data());
    for (std::size_t i = 0; i < e.size(); ++i) {
      z.push_back(e[i] / std::sqrt(star_variance(f.stars[i].s_s, pf.g_s, ns)));
      where.emplace_back(pf.source, i);
    }
  }
  const double med = median(z);
  std::vector<double> dev(z.size());
  for (std::size_t i = 0; i < z.size(); ++i) dev[i] = std::fabs(z[i] - med);
  const double scale = std::fmax(1.4826 * median(dev), 1.0);
  GateOutcome g;
  g.threshold = gate_sigma * scale;
  for (std::size_t i = 0; i < z.size(); ++i) {
    const bool keep = dev[i] <= g.threshold;
    g.n_out += keep ? 0 : 1;
    std::vector<bool>::reference flag = inlier[where[i].first][where[i].second];
    if (flag != keep) {
      flag = keep;
      g.changed = true;
    }
  }
  return g;
}

// Fits, gates and refits until the inlier set settles. Fills the pass counters of `r`.
bool fit_with_gating(const Campaign& c, const std::vector<PreparedFrame>& frames,
                     const NoiseSigmas& ns, const CalibrationOptions& o, FitState& st,
                     FitProblem& fp, CalibrationResult& r, std::string& error) {
  const int n_unknowns = static_cast<int>(fitted_columns(st).size());
  for (int pass = 0; pass < o.max_gate_passes; ++pass) {
    fp = build_problem(c, frames, r.inlier, ns, st);
    if (fp.m <= n_unknowns) {
      error = "too few stars (" + std::to_string(fp.m) + ") for " + std::to_string(n_unknowns) +
              " unknowns";
      return false;
    }
    if (pass == 0) {
      double cost0 = 0.0;
      fp.problem->Evaluate(ceres::Problem::EvaluateOptions(), &cost0, nullptr, nullptr, nullptr);
      r.cost_initial = cost0;
      say(o, "calibrate: " + std::to_string(frames.size()) + " frames, " + std::to_string(fp.m) +
                 " stars, " + std::to_string(n_unknowns) + " unknowns; initial cost " +
                 fmt("%.6g", cost0));
    }
    ceres::Solver::Summary summary;
    const bool usable = solve_problem(*fp.problem, o, summary, r.last_pass_solve_seconds);
    r.solve_seconds += r.last_pass_solve_seconds;
    if (!usable) {
      error = "the solver failed: " + summary.message;
      return false;
    }
    r.n_iterations += static_cast<int>(summary.iterations.size());
    r.n_passes = pass + 1;
    r.cost_final = summary.final_cost;
    say(o, "calibrate: pass " + std::to_string(pass + 1) + ": cost " +
               fmt("%.6g", summary.final_cost) + " after " +
               std::to_string(summary.iterations.size()) + " iterations (" +
               ceres::TerminationTypeToString(summary.termination_type) + ")");
    const GateOutcome g = gate_outliers(c, frames, st, ns, o.gate_sigma, r.inlier);
    r.n_outliers = g.n_out;
    if (!g.changed) break;
    say(o, "calibrate: " + std::to_string(g.n_out) + " outlier stars gated at " +
               fmt("%.3g", g.threshold) + " standardised units; refitting");
  }
  return true;
}

// ---- stage 4: linearisation and covariances -------------------------------------------------

// Whitened Jacobian (chosen columns, in prior units) and residuals at one point, frame by
// frame; optionally the naive per-star form (each star weighted by its own variance only).
struct Linearisation {
  Eigen::MatrixXd jw, jd;
  Eigen::VectorXd rw, rd;
  std::vector<std::pair<int, int>> blocks;  // (first row, rows) per frame
};

Linearisation linearise(const std::vector<FrameCost*>& costs, int m, const std::vector<int>& cols,
                        const double* x, const double* site, bool naive) {
  Linearisation lin;
  const int nc = static_cast<int>(cols.size());
  lin.jw.resize(m, nc);
  lin.rw.resize(m);
  if (naive) {
    lin.jd.resize(m, nc);
    lin.rd.resize(m);
  }
  int row = 0;
  const double* params[] = {x, site};
  for (const FrameCost* fc : costs) {
    const int n = static_cast<int>(fc->frame.stars.size());
    const FrameCostFunction cf(new FrameCost(*fc), n);
    Eigen::VectorXd res(n);
    Eigen::Matrix<double, Eigen::Dynamic, kNumParams, Eigen::RowMajor> jac_p(n, kNumParams);
    Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> jac_s(n, 2);
    double* jacs[] = {jac_p.data(), jac_s.data()};
    cf.Evaluate(params, res.data(), jacs);
    for (int a = 0; a < nc; ++a) {
      const int col = cols[static_cast<std::size_t>(a)];
      if (col < kNumParams) {
        lin.jw.block(row, a, n, 1) = jac_p.col(col) * column_scale(col);
      } else {
        lin.jw.block(row, a, n, 1) = jac_s.col(col - kNumParams) * column_scale(col);
      }
    }
    lin.rw.segment(row, n) = res;
    if (naive) {
      const Eigen::MatrixXd jraw = fc->l * lin.jw.block(row, 0, n, nc);
      const Eigen::VectorXd eraw = fc->l * res;
      const Eigen::VectorXd sd = fc->l.rowwise().norm();  // sqrt(diag R_k)
      for (int i = 0; i < n; ++i) {
        lin.jd.row(row + i) = jraw.row(i) / sd(i);
        lin.rd(row + i) = eraw(i) / sd(i);
      }
    }
    lin.blocks.emplace_back(row, n);
    row += n;
  }
  return lin;
}

// (J^T J)^-1 through the SVD, with singular values floored so a rank-deficient J stays finite.
Eigen::MatrixXd normal_inverse(const Eigen::MatrixXd& jw) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jw, Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  if (sv.size() == 0) return Eigen::MatrixXd(jw.cols(), jw.cols());
  const double floor_sv = std::fmax(sv.maxCoeff(), 1e-300) * 1e-12;
  Eigen::VectorXd inv2(sv.size());
  for (Eigen::Index a = 0; a < sv.size(); ++a) {
    const double s = std::fmax(sv(a), floor_sv);
    inv2(a) = 1.0 / (s * s);
  }
  return svd.matrixV() * inv2.asDiagonal() * svd.matrixV().transpose();
}

Eigen::VectorXd scales_of(const std::vector<int>& cols) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(cols.size()));
  for (Eigen::Index a = 0; a < v.size(); ++a) v(a) = column_scale(cols[static_cast<std::size_t>(a)]);
  return v;
}

// The held parameters' prior variances (prior units) and the fit's response to them: the fit
// moves by S dh = -A^-1 J^T J_h dh when the held values are off by dh.
struct HeldResponse {
  Eigen::MatrixXd sens;  // S: fitted columns x held columns
  Eigen::VectorXd var;   // P_h (diagonal)
};

HeldResponse held_response(const Linearisation& lin, const Linearisation& held,
                           const std::vector<int>& held_cols, const Eigen::MatrixXd& ainv,
                           const CalibrationOptions& o) {
  HeldResponse h;
  h.sens = -ainv * lin.jw.transpose() * held.jw;
  h.var.resize(static_cast<Eigen::Index>(held_cols.size()));
  for (Eigen::Index a = 0; a < h.var.size(); ++a) {
    const int j = held_cols[static_cast<std::size_t>(a)];
    const double s = o.held_prior_sigma[static_cast<std::size_t>(j)] / column_scale(j);
    h.var(a) = s * s;
  }
  return h;
}

// The 14 x 14 in parameter units: the fitted block (cov_scaled, site columns left out), the
// held priors and the fitted-held cross-terms S P_h.
void fill_calibration_cov(const Eigen::MatrixXd& cov_scaled, const std::vector<int>& cols,
                          const HeldResponse* held, const std::vector<int>& held_cols,
                          CalibrationResult& r) {
  r.calibration_cov.setZero();
  const auto at = [&](int a, int b, double v) { r.calibration_cov(a, b) = v * (column_scale(a) * column_scale(b)); };
  for (std::size_t a = 0; a < cols.size(); ++a)
    for (std::size_t b = 0; b < cols.size(); ++b)
      if (cols[a] < kNumParams && cols[b] < kNumParams)
        at(cols[a], cols[b], cov_scaled(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)));
  if (!held) return;
  for (std::size_t h = 0; h < held_cols.size(); ++h) {
    const auto hi = static_cast<Eigen::Index>(h);
    at(held_cols[h], held_cols[h], held->var(hi));
    for (std::size_t a = 0; a < cols.size(); ++a) {
      if (cols[a] >= kNumParams) continue;
      const double c = held->sens(static_cast<Eigen::Index>(a), hi) * held->var(hi);
      at(cols[a], held_cols[h], c);
      at(held_cols[h], cols[a], c);
    }
  }
  r.calibration_cov = (0.5 * (r.calibration_cov + r.calibration_cov.transpose())).eval();  // exactly
}

Eigen::Matrix2d site_ne_m2(const Eigen::Matrix2d& cov_ll, const CalSite& site, const Ellipsoid& e) {
  const double rn = meridian_radius_m(e, site.lat_rad) + site.h_m;
  const double re = (prime_vertical_radius_m(e, site.lat_rad) + site.h_m) * std::cos(site.lat_rad);
  const double off = cov_ll(0, 1) * rn * re;
  Eigen::Matrix2d out;
  out << cov_ll(0, 0) * rn * rn, off, off, cov_ll(1, 1) * re * re;
  return out;
}

// Covariance (per-frame model, plus held priors), the naive and sandwich cross-checks, the
// correlation, per-parameter sigmas and the site block.
void covariances(const Linearisation& lin, const Linearisation* held,
                 const std::vector<int>& cols, const std::vector<int>& held_cols,
                 const CalibrationOptions& o, const Campaign& c, CalibrationResult& r) {
  const int nc = static_cast<int>(cols.size());
  const double dof = static_cast<double>(lin.rw.size() - nc);
  const double s2 = lin.rw.squaredNorm() / dof;
  r.chi2_reduced = s2;
  const Eigen::MatrixXd ainv = normal_inverse(lin.jw);
  Eigen::MatrixXd cov_scaled = s2 * ainv;  // in prior units
  HeldResponse response;
  if (held) {
    response = held_response(lin, *held, held_cols, ainv, o);
    cov_scaled += response.sens * response.var.asDiagonal() * response.sens.transpose();
  }
  cov_scaled = (0.5 * (cov_scaled + cov_scaled.transpose())).eval();  // exactly symmetric
  fill_calibration_cov(cov_scaled, cols, held ? &response : nullptr, held_cols, r);
  const Eigen::VectorXd prior = scales_of(cols);
  r.covariance = prior.asDiagonal() * cov_scaled * prior.asDiagonal();

  const Eigen::MatrixXd ad = lin.jd.transpose() * lin.jd;
  const Eigen::MatrixXd cov_naive =
      (lin.rd.squaredNorm() / dof) * ad.completeOrthogonalDecomposition().pseudoInverse();
  Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(nc, nc);
  for (const auto& [row, n] : lin.blocks) {
    const Eigen::VectorXd gk = lin.jw.block(row, 0, n, nc).transpose() * lin.rw.segment(row, n);
    meat += gk * gk.transpose();
  }
  const double g = static_cast<double>(lin.blocks.size());
  const Eigen::MatrixXd cov_sandwich = (g > 1 ? g / (g - 1) : 1.0) * ainv * meat * ainv;

  r.correlation.resize(nc, nc);
  for (int a = 0; a < nc; ++a) {
    for (int b = 0; b < nc; ++b) {
      r.correlation(a, b) = cov_scaled(a, b) / std::sqrt(cov_scaled(a, a) * cov_scaled(b, b));
    }
  }
  r.sigma.fill(0.0);
  r.sigma_naive.fill(0.0);
  r.sigma_sandwich.fill(0.0);
  for (int a = 0; a < nc; ++a) {
    const int col = cols[static_cast<std::size_t>(a)];
    if (col >= kNumParams) continue;
    const auto j = static_cast<std::size_t>(col);
    r.sigma[j] = std::sqrt(cov_scaled(a, a)) * prior(a);
    r.sigma_naive[j] = std::sqrt(cov_naive(a, a)) * prior(a);
    r.sigma_sandwich[j] = std::sqrt(cov_sandwich(a, a)) * prior(a);
  }
  if (r.site_fitted) {
    r.site_cov_rad2 = r.covariance.bottomRightCorner(2, 2);
    r.site_cov_ne_m2 = site_ne_m2(r.site_cov_rad2, r.site, c.setup.ellipsoid);
  }
}

// ---- stage 5: observability (eq. 61-62) -----------------------------------------------------

// Singular values and V^T of the Jacobian at the start, each row's largest element positive.
Observability observability(const Eigen::MatrixXd& jw0, const std::vector<int>& cols) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd0(jw0, Eigen::ComputeThinV);
  const Eigen::VectorXd sv0 = svd0.singularValues();
  Observability ob;
  ob.params = cols;
  ob.singular_values.assign(sv0.data(), sv0.data() + sv0.size());
  ob.vt = svd0.matrixV().transpose();
  for (Eigen::Index k = 0; k < ob.vt.rows(); ++k) {
    Eigen::Index imax;
    ob.vt.row(k).cwiseAbs().maxCoeff(&imax);
    if (ob.vt(k, imax) < 0) ob.vt.row(k) *= -1.0;
  }
  return ob;
}

// ---- stage 6: warnings ----------------------------------------------------------------------

// Unobservable: even with every other unknown known, the data would fix this one no better
// than its prior scale (sigma = s / |column|). Also: parameters on their validity bound.
std::vector<bool> flag_unobservable(const Eigen::MatrixXd& jw0, const std::vector<int>& cols,
                                    const FitState& st, const CalibrationOptions& o,
                                    CalibrationResult& r) {
  const int nc = static_cast<int>(cols.size());
  const double s = std::sqrt(r.chi2_reduced);
  std::vector<bool> unobs(static_cast<std::size_t>(nc), false);
  for (int a = 0; a < nc; ++a) {
    const int col = cols[static_cast<std::size_t>(a)];
    const std::string name = column_name(col);
    const double ratio = s / std::fmax(jw0.col(a).norm(), 1e-300);
    if (ratio > o.unobservable_ratio) {
      unobs[static_cast<std::size_t>(a)] = true;
      r.unobservable.push_back(name);
      r.warnings.push_back(name + " is unobservable on these data: even alone it is known only to " +
                           fmt("%.3g", ratio) + " times its prior scale" +
                           (col < kNumParams ? " (consider --omit " + name + ")" : ""));
    }
    if (col >= kNumParams) continue;
    const auto j = static_cast<std::size_t>(col);
    if (st.x[j] <= kValidityLow[j] || st.x[j] >= kValidityHigh[j]) {
      r.warnings.push_back(name + " ended on the bound of its validity box (" +
                           fmt("%.6g", st.x[j]) + "): the data do not determine it");
    }
  }
  return unobs;
}

void flag_coupled(const std::vector<int>& cols, const std::vector<bool>& unobs,
                  const CalibrationOptions& o, CalibrationResult& r) {
  const int nc = static_cast<int>(cols.size());
  for (int a = 0; a < nc; ++a) {
    for (int b = a + 1; b < nc; ++b) {
      if (unobs[static_cast<std::size_t>(a)] || unobs[static_cast<std::size_t>(b)]) continue;
      if (std::fabs(r.correlation(a, b)) <= o.coupling_limit) continue;
      const std::string na = column_name(cols[static_cast<std::size_t>(a)]);
      const std::string nb = column_name(cols[static_cast<std::size_t>(b)]);
      r.coupled.emplace_back(na, nb);
      r.warnings.push_back(na + " and " + nb + " are strongly coupled (correlation " +
                           fmt("%+.3f", r.correlation(a, b)) + ")");
    }
  }
}

// Combinations known to worse than their prior size (sigma = s / singular value).
void flag_weak_combinations(const std::vector<int>& cols, const CalibrationOptions& o,
                            CalibrationResult& r) {
  const double s_noise = std::sqrt(r.chi2_reduced);
  const auto nc = static_cast<Eigen::Index>(cols.size());
  for (Eigen::Index k = 0; k < nc; ++k) {
    const double sv = r.svd.singular_values[static_cast<std::size_t>(k)];
    if (sv > s_noise / o.unobservable_ratio) continue;
    std::string parts;
    bool with_site = false;
    for (Eigen::Index a = 0; a < nc; ++a) {
      const double v = r.svd.vt(k, a);
      if (std::fabs(v) < 0.3) continue;
      const int col = cols[static_cast<std::size_t>(a)];
      with_site = with_site || col >= kNumParams;
      parts += (parts.empty() ? "" : ", ") + column_name(col) + fmt(" %+.2f", v);
    }
    r.warnings.push_back("singular value " + std::to_string(k + 1) + " (" + fmt("%.3g", sv) +
                         ") is an unobservable combination: " + parts +
                         (with_site ? " (the site is entangled with these parameters: the "
                                      "campaign cannot tell them from a move of the site)"
                                    : ""));
  }
}

void summary_warnings(int n_skipped, CalibrationResult& r) {
  if (!r.held_unobservable.empty()) {
    std::string list;
    for (const std::string& n : r.held_unobservable) list += (list.empty() ? "" : ", ") + n;
    r.warnings.push_back(list + " held at the configured values: without a known site they only "
                                "move the whole site and are unobservable");
  }
  if (r.n_outliers > 0) {
    r.warnings.push_back(std::to_string(r.n_outliers) + " outlier stars were rejected");
  }
  if (n_skipped > 0) {
    r.warnings.push_back(std::to_string(n_skipped) + " frames were unusable and skipped");
  }
  if (r.chi2_reduced > 4.0) {
    r.warnings.push_back("residuals are " + fmt("%.3g", std::sqrt(r.chi2_reduced)) +
                         " times what the noise model predicts: unmodelled errors remain");
  }
}

// The campaign with the estimated site in place of the starting one.
Campaign with_site(const Campaign& c, const CalSite& site) {
  Campaign out;
  out.site = site;
  out.setup = c.setup;
  out.frames = c.frames;
  return out;
}

// The per-frame fixes with `params` applied, and what the metrics need besides.
struct FrameFixes {
  std::vector<PositionFix> fixes;
  double sum_var_geo = 0.0;  // sum of sigma_geo^2 over the fixes
  double sum_d2 = 0.0;       // sum of squared elevation residuals at the site
  long n_res = 0;
  int n_failed = 0;
};

// One frame's fix (eq. 16 solved over its stars) at `params`; false when it fails.
bool frame_fix(const CalFrame& f, const std::vector<bool>& keep, const CalSetup& setup,
               const CalibrationParams& params, const InclinometerCalibration& ical,
               const Vec3& g_f_site, FrameFixes& out) {
  Vec3 g_a;
  if (gravity_a_from_reading(f.incl, ical, g_a) != Status::kOk) return false;
  const Vec3 g_s = setup.c_sa * g_a;
  std::vector<std::pair<Vec3, Vec3>> used;  // (s_F(t + dt), s~_S)
  for (std::size_t i = 0; i < f.stars.size(); ++i) {
    if (!keep.empty() && !keep[i]) continue;
    const Vec3T<double> a = advance_about_cip_t(f.stars[i].s_f, f.cip_f, setup.rotation_rate_rad_per_s, params.x[kDt]);
    const Vec3 s_f(a.v[0], a.v[1], a.v[2]);
    used.emplace_back(s_f, f.stars[i].s_s);
    const double se = s_f.dot(g_f_site);
    const double cos_elev = std::sqrt(std::fmax(1e-12, 1.0 - se * se));
    const double d = -(f.stars[i].s_s.dot(g_s) - se) / cos_elev;
    out.sum_d2 += d * d;
    ++out.n_res;
  }
  const int n = static_cast<int>(std::min<std::size_t>(used.size(), kMaxStars));
  StarBatch batch;
  if (n < 3 || batch.reset(n, 1) != Status::kOk) return false;
  for (int i = 0; i < n; ++i) {
    batch.set_star(i, used[static_cast<std::size_t>(i)].first,
                   used[static_cast<std::size_t>(i)].second, 0);
  }
  batch.set_gravity(0, g_s);
  GravitySolution sol;
  if (solve_gravity(batch, SolveOptions{}, sol) != Status::kOk) return false;
  const GeoAngles ll = lat_lon_from_gravity_f(sol.g_f);
  out.fixes.push_back(PositionFix{ll.lat_rad + params.x[kDphi], ll.lon_rad, f.orientation});
  FixCovariance cov;
  if (fix_covariance(batch, sol, setup.noise, setup.ellipsoid, cov) == Status::kOk) {
    out.sum_var_geo += cov.sigma_geo_m * cov.sigma_geo_m;
  }
  return true;
}

FrameFixes frame_fixes(const Campaign& c, const CalibrationParams& params,
                       const std::vector<std::vector<bool>>& inlier) {
  FrameFixes out;
  const InclinometerCalibration ical = params.inclinometer();
  const Vec3T<double> gft = gravity_f_t(c.site.lat_rad, c.site.lon_rad, params.x[kDphi]);
  const Vec3 g_f_site(gft.v[0], gft.v[1], gft.v[2]);
  static const std::vector<bool> kAll;
  for (std::size_t k = 0; k < c.frames.size(); ++k) {
    const std::vector<bool>& keep = inlier.empty() ? kAll : inlier[k];
    if (!frame_fix(c.frames[k], keep, c.setup, params, ical, g_f_site, out)) ++out.n_failed;
  }
  return out;
}

}  // namespace

std::string column_name(int column) {
  if (column == kSiteLatColumn) return "site_lat";
  if (column == kSiteLonColumn) return "site_lon";
  return std::string(kParamNames[static_cast<std::size_t>(column)]);
}

double column_scale(int column) {
  return column >= kNumParams ? kSitePriorScaleRad : kPriorScale[static_cast<std::size_t>(column)];
}

std::vector<double> campaign_residuals(const Campaign& c, const CalibrationParams& params) {
  std::vector<double> all;
  for (const CalFrame& f : c.frames) {
    std::vector<double> e(f.stars.size());
    frame_residuals_t(f, c.site, c.setup, params.t_cal_c, params.x.data(), e.data());
    all.insert(all.end(), e.begin(), e.end());
  }
  return all;
}

MetricsSummary evaluate_metrics(const Campaign& c, const CalibrationParams& params,
                                const std::vector<std::vector<bool>>& inlier) {
  MetricsSummary m;
  const FrameFixes ff = frame_fixes(c, params, inlier);
  m.n_failed_fixes = ff.n_failed;
  m.rms_residual_arcsec =
      ff.n_res > 0 ? std::sqrt(ff.sum_d2 / static_cast<double>(ff.n_res)) * kArcsecPerRad : 0.0;
  if (ff.fixes.empty()) return m;
  std::vector<std::int32_t> ids;
  for (const PositionFix& f : ff.fixes) ids.push_back(f.orientation);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::vector<OrientationMean> scratch(ids.size());
  CalibrationMetrics cm;
  if (compute_metrics(ff.fixes, c.site.lat_rad, c.site.lon_rad, c.setup.ellipsoid, scratch, cm) ==
      Status::kOk) {
    m.sigma_w_m = cm.sigma_w_m;
    m.sigma_b_m = cm.sigma_b_m;
    m.sigma_t_m = cm.sigma_t_m;
    m.n_fixes = cm.n_fixes;
    m.n_orientations = cm.n_orientations;
  }
  m.predicted_sigma_t_m = std::sqrt(ff.sum_var_geo / static_cast<double>(ff.fixes.size()));
  return m;
}

bool estimate_site(const Campaign& c, const CalibrationParams& params, CalSite& out) {
  const FrameFixes ff = frame_fixes(c, params, {});
  if (ff.fixes.empty()) return false;
  // Longitudes about the first fix, so that a site on the antimeridian has a sane median.
  const double lon0 = ff.fixes.front().lon_rad;
  std::vector<double> lat, dlon;
  for (const PositionFix& f : ff.fixes) {
    lat.push_back(f.lat_rad);
    dlon.push_back(std::remainder(f.lon_rad - lon0, kTwoPi));
  }
  out.lat_rad = median(lat);
  out.lon_rad = std::remainder(lon0 + median(dlon), kTwoPi);
  out.h_m = c.site.h_m;
  return true;
}

namespace {

// Parameters held with no prior enter calibration_cov with variance 0: a fix made with this
// calibration then counts no error from them, which is right only if their values are known.
void warn_held_without_prior(const FitState& st, const CalibrationOptions& o, CalibrationResult& r) {
  std::string names;
  for (int j = 0; j < kNumParams; ++j) {
    const auto u = static_cast<std::size_t>(j);
    if (st.fit[u] || o.held_prior_sigma[u] > 0.0) continue;
    names += (names.empty() ? "" : ", ") + std::string(kParamNames[u]);
  }
  if (!names.empty() && r.calibration_cov_error.empty())
    r.warnings.push_back("calibration_cov gives " + names + " variance 0 (held, no prior): fixes made with this "
                         "calibration count no error from them (--dt-sigma-s, --dphi-sigma-arcsec give dt and "
                         "dphi one)");
}

// Stage 4-6 on the settled fit: linearise, covariances, observability, warnings.
void analyse(const Campaign& c, const CalibrationParams& start, const CalibrationOptions& o,
             const FitState& st, const FitProblem& fp, int n_skipped, CalibrationResult& r) {
  const std::vector<int> cols = fitted_columns(st);
  const std::vector<int> held_cols = held_columns_with_prior(st, o);
  // Observability describes what the campaign's geometry can determine: linearised at the
  // start, so that a fit of unobservable parameters that wanders (to the validity box) does
  // not change the verdict.
  const double site0[2] = {c.site.lat_rad, c.site.lon_rad};
  const Linearisation lin0 = linearise(fp.costs, fp.m, cols, start.x.data(), site0, false);
  const Linearisation lin = linearise(fp.costs, fp.m, cols, st.x.data(), st.site, true);
  Linearisation held;
  if (!held_cols.empty()) held = linearise(fp.costs, fp.m, held_cols, st.x.data(), st.site, false);
  covariances(lin, held_cols.empty() ? nullptr : &held, cols, held_cols, o, c, r);
  r.calibration_cov_error = host::calibration_cov_error(r.calibration_cov);
  if (!r.calibration_cov_error.empty())
    r.warnings.push_back("calibration_cov is not written (" + r.calibration_cov_error +
                         "): hold the parameters these data cannot determine (--omit)");
  warn_held_without_prior(st, o, r);
  r.svd = observability(lin0.jw, cols);
  const std::vector<bool> unobs = flag_unobservable(lin0.jw, cols, st, o, r);
  flag_coupled(cols, unobs, o, r);
  flag_weak_combinations(cols, o, r);
  summary_warnings(n_skipped, r);
}

}  // namespace

bool calibrate(const Campaign& c, const CalibrationParams& start, const CalibrationOptions& o,
               CalibrationResult& out, std::string& error) {
  if (!check_inputs(c, start, o, error)) return false;
  const NoiseSigmas ns = sigmas_of(c.setup);
  int n_skipped = 0;
  const std::vector<PreparedFrame> frames = prepare_frames(c, start, n_skipped);
  if (frames.empty()) {
    error = "no usable frame (each needs a valid inclinometer reading and unit star vectors)";
    return false;
  }

  CalibrationResult r;
  r.initial = start;
  r.inlier.assign(c.frames.size(), {});
  for (const PreparedFrame& pf : frames) r.inlier[pf.source].assign(c.frames[pf.source].stars.size(), true);

  FitState st;
  st.x = start.x;
  st.site[0] = c.site.lat_rad;
  st.site[1] = c.site.lon_rad;
  st.fit = o.fit;
  st.fit_site = o.fit_site;
  st.t_cal_c = start.t_cal_c;
  if (o.fit_site) {
    for (int j : {kDt, kDphi}) {
      if (st.fit[static_cast<std::size_t>(j)]) r.held_unobservable.emplace_back(kParamNames[static_cast<std::size_t>(j)]);
      st.fit[static_cast<std::size_t>(j)] = false;
    }
  }
  if (count_fitted(st.fit) == 0) {
    error = "no parameter is left to fit (dt_s and dphi_rad are held without a known site)";
    return false;
  }
  r.fit = st.fit;
  r.site_fitted = o.fit_site;

  FitProblem fp;
  if (!fit_with_gating(c, frames, ns, o, st, fp, r, error)) return false;
  r.site = c.site;
  r.site.lat_rad = st.site[0];
  r.site.lon_rad = st.site[1];
  analyse(c, start, o, st, fp, n_skipped, r);

  r.n_frames = static_cast<int>(fp.costs.size());
  r.n_stars = fp.m;
  r.fitted = start;
  r.fitted.x = st.x;
  // Metrics about the site: the known one, or the estimate (sigma_T is then undefined).
  const Campaign about = o.fit_site ? with_site(c, r.site) : Campaign{};
  const Campaign& mc = o.fit_site ? about : c;
  r.before = evaluate_metrics(mc, r.initial, r.inlier);
  r.after = evaluate_metrics(mc, r.fitted, r.inlier);
  if (o.fit_site) {
    r.before.sigma_t_m = r.after.sigma_t_m = std::numeric_limits<double>::quiet_NaN();
  }
  out = std::move(r);
  return true;
}

}  // namespace dss::calib
