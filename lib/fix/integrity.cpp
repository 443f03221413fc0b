#include "fix/integrity.hpp"

#include <cmath>

#include "core/checked_inverse.hpp"
#include "core/chi_square.hpp"
#include "core/elevation_solver.hpp"
#include "fix/centered_sums.hpp"

namespace dss::fix {

const char* to_string(Integrity s) {
  switch (s) {
    case Integrity::kOk: return "ok";
    case Integrity::kExcluded: return "excluded";
    case Integrity::kUnavailable: return "unavailable";
    case Integrity::kTestFailed: return "test failed: no exclusion restores consistency";
    case Integrity::kStuckVectors: return "stuck or duplicated measured vectors";
    case Integrity::kDuplicateStar: return "duplicated catalog star";
    case Integrity::kInclinometerStop: return "inclinometer reading at its stops";
    case Integrity::kInclinometerFrozen: return "inclinometer reading frozen";
    case Integrity::kInclinometerTemperature:
      return "inclinometer temperature outside the calibrated range";
    case Integrity::kNotSolved: return "not solved";
  }
  return "unknown";
}

double star_weight(double gamma, double var_star) {
  return 1.0 / (var_star * std::fmax(1.0 - gamma * gamma, 1e-6));
}

void ThresholdTable::configure(double p_false_alarm) {
  p_false_alarm_ = p_false_alarm;
  z_ = -normal_quantile(p_false_alarm);
  cache_.fill(0.0);
}

double ThresholdTable::threshold(int dof) {
  if (dof < 1) return 0.0;
  if (dof < static_cast<int>(cache_.size())) {
    double& t = cache_[static_cast<std::size_t>(dof)];
    if (!(t > 0.0)) t = chi_square_threshold(dof, p_false_alarm_);
    return t;
  }
  const double v = 2.0 / (9.0 * dof);  // Wilson-Hilferty
  const double c = 1.0 - v + z_ * std::sqrt(v);
  return dof * c * c * c;
}

namespace {

Mat3 unweighted_normal(const FrameRows& rows, RowMask use);

// The weighted sums of a subset about the subset's unweighted raw solution.
CenteredSums weighted_sums(const FrameRows& rows, RowMask use, double var_star) {
  NormalEquations ne;
  for (int i = 0; i < rows.n; ++i)
    if (use >> i & 1u) ne.add(rows.s_f[static_cast<std::size_t>(i)], rows.gamma(i));
  CenteredSums cs;
  Mat3 inv;
  double condition = 0.0;
  if (checked_inverse_3x3(ne.h, 1e14, inv, condition) == Status::kOk) cs.ref = inv * ne.b;
  for (int i = 0; i < rows.n; ++i) {
    if (!(use >> i & 1u)) continue;
    const double gamma = rows.gamma(i);
    cs.add(rows.s_f[static_cast<std::size_t>(i)], gamma, star_weight(gamma, var_star));
  }
  return cs;
}

Mat3 unweighted_normal(const FrameRows& rows, RowMask use) {
  Mat3 h = Mat3::Zero();
  for (int i = 0; i < rows.n; ++i)
    if (use >> i & 1u) h.noalias() += rows.s_f[static_cast<std::size_t>(i)] * rows.s_f[static_cast<std::size_t>(i)].transpose();
  return h;
}

bool well_conditioned(const FrameRows& rows, RowMask use, double max_condition) {
  Mat3 inv;
  double condition = 0.0;
  return checked_inverse_3x3(unweighted_normal(rows, use), max_condition, inv, condition) == Status::kOk;
}

}  // namespace

bool minimise(const CenteredSums& s, bool unit_norm, double& cost) {
  GravitySolution sol;
  SolveOptions options;
  options.max_condition = 1e12;  // the weighted matrix only scores; geometry is checked apart
  const NormalEquations ne = s.normal();
  const Status st = unit_norm ? solve_gravity_unit_norm(ne, options, sol) : solve_gravity(ne, options, sol);
  if (st != Status::kOk) return false;
  cost = std::fmax(0.0, s.cost(sol.g_f_raw));
  return true;
}

TestResult frame_statistic(const FrameRows& rows, RowMask use, double var_star, bool unit_norm) {
  TestResult r;
  const CenteredSums cs = weighted_sums(rows, use, var_star);
  r.dof = cs.n - solve_parameters(unit_norm);
  if (r.dof < 1) return r;
  r.computed = minimise(cs, unit_norm, r.statistic);
  return r;
}

namespace {

struct Candidate {
  RowMask use = 0;
  TestResult test;
  bool passes = false;
};

Candidate score(const FrameRows& rows, RowMask use, double var_star, bool unit_norm,
                double max_condition, ThresholdTable& thresholds) {
  Candidate c;
  c.use = use;
  c.test = frame_statistic(rows, use, var_star, unit_norm);
  c.passes = c.test.computed && c.test.dof >= 1 &&
             c.test.statistic <= thresholds.threshold(c.test.dof) &&
             well_conditioned(rows, use, max_condition);
  return c;
}

// Keeps the better of two candidates: passing first, then the smaller statistic.
void keep_better(Candidate& best, const Candidate& c) {
  if (!c.test.computed) return;
  if (!best.test.computed || (c.passes && !best.passes) ||
      (c.passes == best.passes && c.test.statistic < best.test.statistic))
    best = c;
}

}  // namespace

ExclusionResult test_and_exclude(const FrameRows& rows, double var_star, bool unit_norm,
                                 const IntegrityConfig& config, double max_condition,
                                 ThresholdTable& thresholds) {
  ExclusionResult out;
  const RowMask all = all_rows(rows.n);
  out.use = all;
  const int p = solve_parameters(unit_norm);
  out.test = frame_statistic(rows, all, var_star, unit_norm);
  if (!out.test.computed || out.test.dof < 1) {
    out.state = Integrity::kUnavailable;
    return out;
  }
  if (out.test.statistic <= thresholds.threshold(out.test.dof)) {
    // Passed; without a star to spare for exclusion no protection level can be claimed.
    out.state = rows.n - 1 - p >= 1 ? Integrity::kOk : Integrity::kUnavailable;
    return out;
  }
  Candidate base;
  base.use = all;
  base.test = out.test;
  for (int k = 1; k <= config.max_excluded && rows.n - k - p >= 1; ++k) {
    Candidate best;
    if (k <= 2) {  // exhaustive over singles and pairs
      for (int i = 0; i < rows.n; ++i) {
        const RowMask without_i = all & ~(RowMask{1} << i);
        if (k == 1) {
          keep_better(best, score(rows, without_i, var_star, unit_norm, max_condition, thresholds));
          continue;
        }
        for (int j = i + 1; j < rows.n; ++j)
          keep_better(best, score(rows, without_i & ~(RowMask{1} << j), var_star, unit_norm,
                                  max_condition, thresholds));
      }
    } else {  // greedy: the best set of k - 1 and one more
      for (int i = 0; i < rows.n; ++i)
        if (base.use >> i & 1u)
          keep_better(best, score(rows, base.use & ~(RowMask{1} << i), var_star, unit_norm,
                                  max_condition, thresholds));
    }
    if (best.passes) {
      out.state = Integrity::kExcluded;
      out.use = best.use;
      out.n_excluded = k;
      out.test = best.test;
      return out;
    }
    if (best.test.computed) base = best;
  }
  out.state = Integrity::kTestFailed;
  return out;
}

double missed_noncentrality_root(double threshold, double p_missed) {
  if (!(p_missed < 1.0)) return 0.0;
  return std::fmax(0.0, std::sqrt(threshold) - normal_quantile(p_missed));
}

void MissedDetection::update(double threshold, int n, int pool_frames, const IntegrityConfig& c) {
  if (n == n_ && pool_frames == frames_ && threshold == threshold_) return;
  n_ = n;
  frames_ = pool_frames;
  threshold_ = threshold;
  const double p = c.p_fault_per_star;
  pairs = c.max_excluded >= 2 && pool_frames == 1;
  const double n_single = static_cast<double>(n) * pool_frames;
  const double n_pair = pairs ? 0.5 * n * (n - 1) : 0.0;
  const double hypotheses = n_single + n_pair;
  const double risk = 0.5 * c.integrity_risk;  // the other half: fault-free
  mu_single = missed_noncentrality_root(threshold, risk / (hypotheses * p));
  mu_pair = pairs ? missed_noncentrality_root(threshold, risk / (hypotheses * p * p)) : 0.0;
}

FaultBound fault_bound(const FrameRows& rows, RowMask use, double var_star, const Mat3& h_inv,
                       const Vec3& north_m, const Vec3& east_m, const IntegrityConfig& config,
                       int pool_frames, double threshold, MissedDetection& md) {
  FaultBound out;
  Mat3 a = Mat3::Zero();
  int n = 0;
  for (int i = 0; i < rows.n; ++i) {
    if (!(use >> i & 1u)) continue;
    const Vec3& s = rows.s_f[static_cast<std::size_t>(i)];
    a.noalias() += star_weight(rows.gamma(i), var_star) * (s * s.transpose());
    ++n;
  }
  Mat3 a_inv;
  double condition = 0.0;
  if (checked_inverse_3x3(a, 1e14, a_inv, condition) != Status::kOk) return out;
  const int frames = pool_frames < 1 ? 1 : pool_frames;
  md.update(threshold, n, frames, config);
  // Per star: the horizontal error per unit fault (h_i, metres) and the test's information
  // about it, q_i = w_i - w_i^2 s_i^T A^-1 s_i (the diagonal of W - W S A^-1 S^T W).
  std::array<Vec2, kMaxRowsPerFrame> h;
  std::array<Vec3, kMaxRowsPerFrame> a_inv_s;
  std::array<double, kMaxRowsPerFrame> q, w, hh;
  for (int i = 0; i < rows.n; ++i) {
    if (!(use >> i & 1u)) continue;
    const auto ii = static_cast<std::size_t>(i);
    const Vec3& s = rows.s_f[ii];
    w[ii] = star_weight(rows.gamma(i), var_star);
    a_inv_s[ii] = a_inv * s;
    q[ii] = std::fmax(w[ii] - w[ii] * w[ii] * s.dot(a_inv_s[ii]), 1e-300);
    const Vec3 d = h_inv * s;
    h[ii] = Vec2(north_m.dot(d), east_m.dot(d));
    hh[ii] = h[ii].squaredNorm();
    out.pl_fault_m = std::fmax(out.pl_fault_m, std::sqrt(hh[ii] / q[ii]) * md.mu_single);
    if (frames > 1) out.q_scaled.noalias() += (md.mu_single * md.mu_single / q[ii]) * (s * s.transpose());
  }
  if (!md.pairs || md.mu_pair <= 0.0) return out;
  double top_max = 0.0;
  for (int i = 0; i < rows.n; ++i) {
    if (!(use >> i & 1u)) continue;
    const auto ii = static_cast<std::size_t>(i);
    for (int j = i + 1; j < rows.n; ++j) {
      if (!(use >> j & 1u)) continue;
      const auto jj = static_cast<std::size_t>(j);
      // Largest |F b|^2 / (b^T Q b) over the pair's fault vectors b: the top eigenvalue of
      // Q^-1 F^T F (2 x 2), F = [h_i h_j], Q the pair's block of W - W S A^-1 S^T W.
      const double qij = -w[ii] * w[jj] * rows.s_f[ii].dot(a_inv_s[jj]);
      const double det_q = q[ii] * q[jj] - qij * qij;
      if (!(det_q > 0.0)) continue;
      const double hij = h[ii].dot(h[jj]);
      const double tr = (q[jj] * hh[ii] - 2.0 * qij * hij + q[ii] * hh[jj]) / det_q;
      const double det_m = (hh[ii] * hh[jj] - hij * hij) / det_q;
      top_max = std::fmax(top_max, 0.5 * tr + std::sqrt(std::fmax(0.0, 0.25 * tr * tr - det_m)));
    }
  }
  out.pl_fault_m = std::fmax(out.pl_fault_m, std::sqrt(top_max) * md.mu_pair);
  return out;
}

double fault_free_bound_m(const Mat2& c, double integrity_risk) {
  const double tr = c.trace(), det = c.determinant();
  const double major = 0.5 * tr + std::sqrt(std::fmax(0.0, 0.25 * tr * tr - det));
  // Half the risk is the fault-free share. r^2 <= sigma_major^2 chi2_2, and
  // P(chi2_2 > k^2) = exp(-k^2 / 2): a bound for any shape of the error ellipse.
  const double k = std::sqrt(-2.0 * std::log(0.5 * integrity_risk));
  return k * std::sqrt(std::fmax(0.0, major));
}

}  // namespace dss::fix
