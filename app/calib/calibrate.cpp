#include "calib/calibrate.hpp"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "calib/residual_model.hpp"
#include "core/elevation_solver.hpp"
#include "core/frames.hpp"
#include "core/metrics.hpp"
#include "core/star_batch.hpp"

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
  CalSite site;
  Mat3 c_sa;
  double t_cal_c;
  Eigen::MatrixXd linv;  // R_k^-1/2 as the inverse Cholesky factor (lower triangular)
  Eigen::MatrixXd l;     // the Cholesky factor itself

  template <typename T>
  bool operator()(const T* p, T* out) const {
    const std::size_t n = frame.stars.size();
    std::vector<T> e(n);
    frame_residuals_t(frame, site, c_sa, t_cal_c, p, e.data());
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

}  // namespace

std::vector<double> campaign_residuals(const Campaign& c, const CalibrationParams& params) {
  std::vector<double> all;
  for (const CalFrame& f : c.frames) {
    std::vector<double> e(f.stars.size());
    frame_residuals_t(f, c.site, c.setup.c_sa, params.t_cal_c, params.x.data(), e.data());
    all.insert(all.end(), e.begin(), e.end());
  }
  return all;
}

MetricsSummary evaluate_metrics(const Campaign& c, const CalibrationParams& params,
                                const std::vector<std::vector<bool>>& inlier) {
  MetricsSummary m;
  const InclinometerCalibration ical = params.inclinometer();
  const Vec3T<double> gft = gravity_f_t(c.site.lat_rad, c.site.lon_rad, params.x[kDphi]);
  const Vec3 g_f_site(gft.v[0], gft.v[1], gft.v[2]);
  std::vector<PositionFix> fixes;
  double sum_d2 = 0.0, sum_var_geo = 0.0;
  long n_res = 0;
  StarBatch batch;
  for (std::size_t k = 0; k < c.frames.size(); ++k) {
    const CalFrame& f = c.frames[k];
    Vec3 g_a;
    if (gravity_a_from_reading(f.incl, ical, g_a) != Status::kOk) {
      ++m.n_failed_fixes;
      continue;
    }
    const Vec3 g_s = c.setup.c_sa * g_a;
    std::vector<std::pair<Vec3, Vec3>> used;  // (s_F(t + dt), s~_S)
    for (std::size_t i = 0; i < f.stars.size(); ++i) {
      if (!inlier.empty() && !inlier[k].empty() && !inlier[k][i]) continue;
      const Vec3T<double> a = advance_about_cip_t(f.stars[i].s_f, f.cip_f, params.x[kDt]);
      const Vec3 s_f(a.v[0], a.v[1], a.v[2]);
      used.emplace_back(s_f, f.stars[i].s_s);
      const double se = s_f.dot(g_f_site);
      const double cos_elev = std::sqrt(std::fmax(1e-12, 1.0 - se * se));
      const double d = -(f.stars[i].s_s.dot(g_s) - se) / cos_elev;
      sum_d2 += d * d;
      ++n_res;
    }
    const int n = static_cast<int>(std::min<std::size_t>(used.size(), kMaxStars));
    if (n < 3 || batch.reset(n, 1) != Status::kOk) {
      ++m.n_failed_fixes;
      continue;
    }
    for (int i = 0; i < n; ++i) {
      batch.set_star(i, used[static_cast<std::size_t>(i)].first,
                     used[static_cast<std::size_t>(i)].second, 0);
    }
    batch.set_gravity(0, g_s);
    GravitySolution sol;
    if (solve_gravity(batch, SolveOptions{}, sol) != Status::kOk) {
      ++m.n_failed_fixes;
      continue;
    }
    const GeoAngles ll = lat_lon_from_gravity_f(sol.g_f);
    fixes.push_back(PositionFix{ll.lat_rad + params.x[kDphi], ll.lon_rad, f.orientation});
    FixCovariance cov;
    if (fix_covariance(batch, sol, c.setup.noise, c.setup.ellipsoid, cov) == Status::kOk) {
      sum_var_geo += cov.sigma_geo_m * cov.sigma_geo_m;
    }
  }
  m.rms_residual_arcsec = n_res > 0 ? std::sqrt(sum_d2 / static_cast<double>(n_res)) * kArcsecPerRad : 0.0;
  if (fixes.empty()) return m;
  std::vector<std::int32_t> ids;
  for (const PositionFix& f : fixes) ids.push_back(f.orientation);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::vector<OrientationMean> scratch(ids.size());
  CalibrationMetrics cm;
  if (compute_metrics(fixes, c.site.lat_rad, c.site.lon_rad, c.setup.ellipsoid, scratch, cm) ==
      Status::kOk) {
    m.sigma_w_m = cm.sigma_w_m;
    m.sigma_b_m = cm.sigma_b_m;
    m.sigma_t_m = cm.sigma_t_m;
    m.n_fixes = cm.n_fixes;
    m.n_orientations = cm.n_orientations;
  }
  m.predicted_sigma_t_m = std::sqrt(sum_var_geo / static_cast<double>(fixes.size()));
  return m;
}

bool calibrate(const Campaign& c, const CalibrationParams& start, const CalibrationOptions& o,
               CalibrationResult& out, std::string& error) {
  const int n_fit = count_fitted(o.fit);
  if (n_fit == 0) {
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
  const NoiseSigmas ns = sigmas_of(c.setup);
  const InclinometerCalibration ical0 = start.inclinometer();

  // Frames the model can use: a valid reading, finite unit vectors, at least one star.
  std::vector<PreparedFrame> frames;
  int n_skipped = 0;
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
  if (frames.empty()) {
    error = "no usable frame (each needs a valid inclinometer reading and unit star vectors)";
    return false;
  }

  CalibrationResult r;
  r.initial = start;
  r.fit = o.fit;
  r.inlier.assign(c.frames.size(), {});
  for (const PreparedFrame& pf : frames) r.inlier[pf.source].assign(c.frames[pf.source].stars.size(), true);

  std::vector<int> constant;
  for (int j = 0; j < kNumParams; ++j) {
    if (!o.fit[static_cast<std::size_t>(j)]) constant.push_back(j);
  }

  std::array<double, kNumParams> x = start.x;
  std::vector<FrameCost*> costs;  // owned by the problem of the last pass
  std::unique_ptr<ceres::Problem> problem;
  bool first_pass = true;
  for (int pass = 0; pass < o.max_gate_passes; ++pass) {
    problem = std::make_unique<ceres::Problem>();
    costs.clear();
    problem->AddParameterBlock(x.data(), kNumParams);
    if (!constant.empty()) {
      problem->SetManifold(x.data(), new ceres::SubsetManifold(kNumParams, constant));
    }
    for (int j = 0; j < kNumParams; ++j) {
      const auto u = static_cast<std::size_t>(j);
      if (!o.fit[u]) continue;
      problem->SetParameterLowerBound(x.data(), j, kValidityLow[u]);
      problem->SetParameterUpperBound(x.data(), j, kValidityHigh[u]);
    }
    int m = 0;
    for (const PreparedFrame& pf : frames) {
      auto* fc = new FrameCost;
      fc->frame = subset(c.frames[pf.source], r.inlier[pf.source]);
      if (fc->frame.stars.empty()) {
        delete fc;
        continue;
      }
      fc->site = c.site;
      fc->c_sa = c.setup.c_sa;
      fc->t_cal_c = start.t_cal_c;
      const Eigen::MatrixXd cov = frame_covariance(fc->frame, pf.g_s, ns);
      const Eigen::LLT<Eigen::MatrixXd> llt(cov);
      if (llt.info() != Eigen::Success) {
        delete fc;
        continue;
      }
      fc->l = llt.matrixL();
      const Eigen::Index n = cov.rows();
      fc->linv = llt.matrixL().solve(Eigen::MatrixXd::Identity(n, n));
      const int nres = static_cast<int>(fc->frame.stars.size());
      m += nres;
      costs.push_back(fc);
      problem->AddResidualBlock(
          new ceres::AutoDiffCostFunction<FrameCost, ceres::DYNAMIC, kNumParams>(fc, nres),
          nullptr, x.data());
    }
    if (m <= n_fit) {
      error = "too few stars (" + std::to_string(m) + ") for " + std::to_string(n_fit) + " parameters";
      return false;
    }
    if (first_pass) {
      double cost0 = 0.0;
      problem->Evaluate(ceres::Problem::EvaluateOptions(), &cost0, nullptr, nullptr, nullptr);
      r.cost_initial = cost0;
      say(o, "calibrate: " + std::to_string(frames.size()) + " frames, " + std::to_string(m) +
                 " stars, " + std::to_string(n_fit) + " parameters; initial cost " +
                 fmt("%.6g", cost0));
      first_pass = false;
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = o.max_iterations;
    so.function_tolerance = 1e-14;
    so.gradient_tolerance = 1e-16;
    so.parameter_tolerance = 1e-14;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    so.num_threads = 1;
    ceres::Solver::Summary summary;
    const auto t0 = std::chrono::steady_clock::now();
    ceres::Solve(so, problem.get(), &summary);
    r.last_pass_solve_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.solve_seconds += r.last_pass_solve_seconds;
    if (!summary.IsSolutionUsable()) {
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

    // Gate: standardised residuals of every star against a robust scale.
    std::vector<double> z;
    std::vector<std::pair<std::size_t, std::size_t>> where;
    for (const PreparedFrame& pf : frames) {
      const CalFrame& f = c.frames[pf.source];
      std::vector<double> e(f.stars.size());
      frame_residuals_t(f, c.site, c.setup.c_sa, start.t_cal_c, x.data(), e.data());
      for (std::size_t i = 0; i < e.size(); ++i) {
        z.push_back(e[i] / std::sqrt(star_variance(f.stars[i].s_s, pf.g_s, ns)));
        where.emplace_back(pf.source, i);
      }
    }
    const double med = median(z);
    std::vector<double> dev(z.size());
    for (std::size_t i = 0; i < z.size(); ++i) dev[i] = std::fabs(z[i] - med);
    const double scale = std::fmax(1.4826 * median(dev), 1.0);
    bool changed = false;
    int n_out = 0;
    for (std::size_t i = 0; i < z.size(); ++i) {
      const bool keep = dev[i] <= o.gate_sigma * scale;
      n_out += keep ? 0 : 1;
      std::vector<bool>::reference flag = r.inlier[where[i].first][where[i].second];
      if (flag != keep) {
        flag = keep;
        changed = true;
      }
    }
    r.n_outliers = n_out;
    if (!changed) break;
    say(o, "calibrate: " + std::to_string(n_out) + " outlier stars gated at " +
               fmt("%.3g", o.gate_sigma * scale) + " standardised units; refitting");
  }

  // Jacobian and residuals of the whitened problem at the optimum, frame by frame.
  std::vector<int> idx;
  for (int j = 0; j < kNumParams; ++j) {
    if (o.fit[static_cast<std::size_t>(j)]) idx.push_back(j);
  }
  int m = 0;
  for (const FrameCost* fc : costs) m += static_cast<int>(fc->frame.stars.size());
  std::vector<std::pair<int, int>> blocks;  // (first row, rows) per frame
  // Whitened Jacobian (columns in prior units) and residuals at `at`; optionally the naive
  // per-star form (each star weighted by its own variance only).
  const auto assemble = [&](const double* at, Eigen::MatrixXd& jw, Eigen::VectorXd& rw,
                            Eigen::MatrixXd* jd, Eigen::VectorXd* rd) {
    jw.resize(m, n_fit);
    rw.resize(m);
    if (jd) jd->resize(m, n_fit);
    if (rd) rd->resize(m);
    blocks.clear();
    int row = 0;
    const double* params[] = {at};
    for (const FrameCost* fc : costs) {
      const int n = static_cast<int>(fc->frame.stars.size());
      ceres::AutoDiffCostFunction<FrameCost, ceres::DYNAMIC, kNumParams> cf(new FrameCost(*fc), n);
      Eigen::VectorXd res(n);
      Eigen::Matrix<double, Eigen::Dynamic, kNumParams, Eigen::RowMajor> jac(n, kNumParams);
      double* jacs[] = {jac.data()};
      cf.Evaluate(params, res.data(), jacs);
      for (int a = 0; a < n_fit; ++a) {
        const auto j = static_cast<std::size_t>(idx[static_cast<std::size_t>(a)]);
        jw.block(row, a, n, 1) = jac.col(static_cast<Eigen::Index>(j)) * kPriorScale[j];
      }
      rw.segment(row, n) = res;
      if (jd && rd) {
        const Eigen::MatrixXd jraw = fc->l * jw.block(row, 0, n, n_fit);
        const Eigen::VectorXd eraw = fc->l * res;
        const Eigen::VectorXd sd = fc->l.rowwise().norm();  // sqrt(diag R_k)
        for (int i = 0; i < n; ++i) {
          jd->row(row + i) = jraw.row(i) / sd(i);
          (*rd)(row + i) = eraw(i) / sd(i);
        }
      }
      blocks.emplace_back(row, n);
      row += n;
    }
  };
  Eigen::MatrixXd jw, jd, jw0;
  Eigen::VectorXd rw, rd, rw0;
  // Observability describes what the campaign's geometry can determine: linearised at the
  // starting calibration, so that a fit of unobservable parameters that wanders (to the
  // validity box) does not change the verdict.
  assemble(start.x.data(), jw0, rw0, nullptr, nullptr);
  assemble(x.data(), jw, rw, &jd, &rd);
  const double dof = static_cast<double>(m - n_fit);
  const double s2 = rw.squaredNorm() / dof;
  r.chi2_reduced = s2;

  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jw, Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  const double floor_sv = std::fmax(sv(0), 1e-300) * 1e-12;
  Eigen::VectorXd inv2(n_fit);
  for (int a = 0; a < n_fit; ++a) {
    const double s = std::fmax(sv(a), floor_sv);
    inv2(a) = 1.0 / (s * s);
  }
  const Eigen::MatrixXd ainv = svd.matrixV() * inv2.asDiagonal() * svd.matrixV().transpose();
  Eigen::VectorXd prior(n_fit);
  for (int a = 0; a < n_fit; ++a) prior(a) = kPriorScale[static_cast<std::size_t>(idx[static_cast<std::size_t>(a)])];
  const Eigen::MatrixXd cov_scaled = s2 * ainv;  // in prior units
  r.covariance = prior.asDiagonal() * cov_scaled * prior.asDiagonal();

  // Naive per-star covariance and the cluster-robust sandwich, for comparison.
  const Eigen::MatrixXd ad = jd.transpose() * jd;
  const Eigen::MatrixXd cov_naive =
      (rd.squaredNorm() / dof) * ad.completeOrthogonalDecomposition().pseudoInverse();
  Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(n_fit, n_fit);
  for (const auto& [row, n] : blocks) {
    const Eigen::VectorXd gk = jw.block(row, 0, n, n_fit).transpose() * rw.segment(row, n);
    meat += gk * gk.transpose();
  }
  const double g = static_cast<double>(blocks.size());
  const Eigen::MatrixXd cov_sandwich = (g > 1 ? g / (g - 1) : 1.0) * ainv * meat * ainv;

  r.correlation.resize(n_fit, n_fit);
  for (int a = 0; a < n_fit; ++a) {
    for (int b = 0; b < n_fit; ++b) {
      r.correlation(a, b) = cov_scaled(a, b) / std::sqrt(cov_scaled(a, a) * cov_scaled(b, b));
    }
  }
  r.sigma.fill(0.0);
  r.sigma_naive.fill(0.0);
  r.sigma_sandwich.fill(0.0);
  for (int a = 0; a < n_fit; ++a) {
    const std::size_t j = static_cast<std::size_t>(idx[static_cast<std::size_t>(a)]);
    r.sigma[j] = std::sqrt(cov_scaled(a, a)) * prior(a);
    r.sigma_naive[j] = std::sqrt(cov_naive(a, a)) * prior(a);
    r.sigma_sandwich[j] = std::sqrt(cov_sandwich(a, a)) * prior(a);
  }

  // Observability (eq. 61-62): singular values and V^T, each row's largest element positive.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd0(jw0, Eigen::ComputeThinV);
  const Eigen::VectorXd sv0 = svd0.singularValues();
  r.svd.params = idx;
  r.svd.singular_values.assign(sv0.data(), sv0.data() + sv0.size());
  r.svd.vt = svd0.matrixV().transpose();
  for (int k = 0; k < n_fit; ++k) {
    Eigen::Index imax;
    r.svd.vt.row(k).cwiseAbs().maxCoeff(&imax);
    if (r.svd.vt(k, imax) < 0) r.svd.vt.row(k) *= -1.0;
  }

  const auto name = [&](int a) {
    return std::string(kParamNames[static_cast<std::size_t>(idx[static_cast<std::size_t>(a)])]);
  };
  // Unobservable: even with every other parameter known, the data would fix this one no
  // better than its prior scale (sigma = s / |column|). Coupled: determined only together.
  std::vector<bool> unobs(static_cast<std::size_t>(n_fit), false);
  for (int a = 0; a < n_fit; ++a) {
    const double ratio = std::sqrt(s2) / std::fmax(jw0.col(a).norm(), 1e-300);
    if (ratio > o.unobservable_ratio) {
      unobs[static_cast<std::size_t>(a)] = true;
      r.unobservable.push_back(name(a));
      r.warnings.push_back(name(a) + " is unobservable on these data: even alone it is known only to " +
                           fmt("%.3g", ratio) + " times its prior scale (consider --omit " +
                           name(a) + ")");
    }
    const auto j = static_cast<std::size_t>(idx[static_cast<std::size_t>(a)]);
    if (x[j] <= kValidityLow[j] || x[j] >= kValidityHigh[j]) {
      r.warnings.push_back(name(a) + " ended on the bound of its validity box (" +
                           fmt("%.6g", x[j]) + "): the data do not determine it");
    }
  }
  for (int a = 0; a < n_fit; ++a) {
    for (int b = a + 1; b < n_fit; ++b) {
      if (unobs[static_cast<std::size_t>(a)] || unobs[static_cast<std::size_t>(b)]) continue;
      if (std::fabs(r.correlation(a, b)) > o.coupling_limit) {
        r.coupled.emplace_back(name(a), name(b));
        r.warnings.push_back(name(a) + " and " + name(b) + " are strongly coupled (correlation " +
                             fmt("%+.3f", r.correlation(a, b)) + ")");
      }
    }
  }
  const double s_noise = std::sqrt(s2);
  for (int k = 0; k < n_fit; ++k) {
    // A combination known to worse than its prior size (sigma = s / singular value).
    if (sv0(k) > s_noise / o.unobservable_ratio) continue;
    std::string parts;
    for (int a = 0; a < n_fit; ++a) {
      const double v = r.svd.vt(k, a);
      if (std::fabs(v) >= 0.3) parts += (parts.empty() ? "" : ", ") + name(a) + fmt(" %+.2f", v);
    }
    r.warnings.push_back("singular value " + std::to_string(k + 1) + " (" + fmt("%.3g", sv0(k)) +
                         ") is an unobservable combination: " + parts);
  }
  if (r.n_outliers > 0) {
    r.warnings.push_back(std::to_string(r.n_outliers) + " outlier stars were rejected");
  }
  if (n_skipped > 0) {
    r.warnings.push_back(std::to_string(n_skipped) + " frames were unusable and skipped");
  }
  if (s2 > 4.0) {
    r.warnings.push_back("residuals are " + fmt("%.3g", std::sqrt(s2)) +
                         " times what the noise model predicts: unmodelled errors remain");
  }

  r.n_frames = static_cast<int>(costs.size());
  r.n_stars = m;
  r.fitted = start;
  r.fitted.x = x;
  r.before = evaluate_metrics(c, r.initial, r.inlier);
  r.after = evaluate_metrics(c, r.fitted, r.inlier);
  out = std::move(r);
  return true;
}

}  // namespace dss::calib
