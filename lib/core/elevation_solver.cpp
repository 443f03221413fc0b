#include "core/elevation_solver.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/checked_inverse.hpp"

namespace dss {

namespace {

// Normal equations H = S_F^T S_F and b = S_F^T gamma~, by explicit O(N) sums (no GEMM path,
// no temporaries).
void normal_equations(const StarBatch& batch, NormalEquations& ne) {
  double h00 = 0, h01 = 0, h02 = 0, h11 = 0, h12 = 0, h22 = 0;
  double b0 = 0, b1 = 0, b2 = 0, c = 0;
  for (int i = 0; i < batch.n_stars; ++i) {
    const double x = batch.star_f(i, 0), y = batch.star_f(i, 1), z = batch.star_f(i, 2);
    const double g = batch.gamma(i);
    h00 += x * x; h01 += x * y; h02 += x * z;
    h11 += y * y; h12 += y * z; h22 += z * z;
    b0 += g * x; b1 += g * y; b2 += g * z;
    c += g * g;
  }
  ne.h << h00, h01, h02, h01, h11, h12, h02, h12, h22;
  ne.b << b0, b1, b2;
  ne.gamma_sq = c;
  ne.n_stars = batch.n_stars;
}

Status check_batch(const StarBatch& batch) { return batch.validate(); }

}  // namespace

double elevation_cost(const StarBatch& batch, const Vec3& g_f) {
  double cost = 0.0;
  for (int i = 0; i < batch.n_stars; ++i) {
    const double e = elevation_residual(batch, i, g_f);
    cost += e * e;
  }
  return cost;
}

double rms_residual_rad(const StarBatch& batch, const Vec3& g_f) {
  if (batch.n_stars == 0) return 0.0;
  const Vec3 g = g_f.normalized();
  double sum = 0.0;
  for (int i = 0; i < batch.n_stars; ++i) {
    const double sg = batch.star_f.row(i).dot(g.transpose());
    const double cos_elev = std::sqrt(std::fmax(1e-12, 1.0 - sg * sg));
    const double d = -elevation_residual(batch, i, g) / cos_elev;
    sum += d * d;
  }
  return std::sqrt(sum / batch.n_stars);
}

Status solve_gravity(const StarBatch& batch, const SolveOptions& options, GravitySolution& out) {
  const Status valid = check_batch(batch);
  if (valid != Status::kOk) return valid;
  NormalEquations ne;
  normal_equations(batch, ne);
  const Status st = solve_gravity(ne, options, out);
  if (st == Status::kOk) out.cost = elevation_cost(batch, out.g_f_raw);  // exact, not from sums
  return st;
}

Status solve_gravity(const NormalEquations& ne, const SolveOptions& options, GravitySolution& out) {
  if (ne.n_stars < 3) return Status::kTooFewStars;
  Mat3 h_inv;
  double condition = 0.0;
  const Status inv = checked_inverse_3x3(ne.h, options.max_condition, h_inv, condition);
  if (inv != Status::kOk) return inv;
  const Vec3 g = h_inv * ne.b;
  const double norm = g.norm();
  if (!(norm > 1e-6) || !std::isfinite(norm)) return Status::kInvalidInput;
  out.g_f_raw = g;
  out.g_f = g / norm;
  out.normal = ne.h;
  out.normal_inverse = h_inv;
  out.unit_norm = false;
  out.condition = condition;
  out.lagrange = 0.0;
  out.cost = ne.cost(g);
  out.n_stars = ne.n_stars;
  return Status::kOk;
}

Status solve_gravity_unit_norm(const StarBatch& batch, const SolveOptions& options,
                               GravitySolution& out) {
  const Status valid = check_batch(batch);
  if (valid != Status::kOk) return valid;
  NormalEquations ne;
  normal_equations(batch, ne);
  const Status st = solve_gravity_unit_norm(ne, options, out);
  if (st == Status::kOk) out.cost = elevation_cost(batch, out.g_f);  // exact, not from sums
  return st;
}

Status solve_gravity_unit_norm(const NormalEquations& ne, const SolveOptions& options,
                               GravitySolution& out) {
  if (ne.n_stars < 3) return Status::kTooFewStars;
  const Mat3& h = ne.h;
  const Vec3& b = ne.b;
  Mat3 h_inv;
  double condition = 0.0;
  const Status inv = checked_inverse_3x3(h, options.max_condition, h_inv, condition);
  if (inv != Status::kOk) return inv;

  // H = V diag(d) V^T with d ascending; in that basis the constrained stationary points are
  // g(L) = sum_i c_i / (d_i - L) v_i with |g(L)| = 1, and the global minimum is the one with
  // L <= d_0 (the smallest eigenvalue). With t = d_0 - L >= 0, h(t) = sum c_i^2/(d_i-d_0+t)^2
  // falls monotonically from +inf (if c_0 != 0) to 0, so h(t) = 1 has exactly one root, in
  // [|c_0|, |b|].
  Eigen::SelfAdjointEigenSolver<Mat3> eig(h);
  if (eig.info() != Eigen::Success) return Status::kNoConvergence;
  const Vec3 d = eig.eigenvalues();
  const Mat3 v = eig.eigenvectors();
  const Vec3 c = v.transpose() * b;
  const Vec3 gap(0.0, d(1) - d(0), d(2) - d(0));

  const double b_norm = b.norm();
  Vec3 g;
  double lagrange;
  // Hard case: c_0 ~ 0 and the other components alone give |g| < 1 at L = d_0. An eigenvalue
  // equal to d_0 (to rounding: which side of zero its gap lands on differs between FPUs) belongs
  // to the same minimising eigenspace and must carry no component of b either.
  const double tiny_gap = 1e-12 * std::fabs(d(2));
  const double tiny_c = 1e-14 * b_norm;
  double q_rest = 0.0;
  bool degenerate_ok = true;
  for (int i = 1; i < 3; ++i) {
    if (gap(i) > tiny_gap) q_rest += c(i) * c(i) / (gap(i) * gap(i));
    else if (std::fabs(c(i)) > tiny_c) degenerate_ok = false;
  }
  if (std::fabs(c(0)) <= tiny_c && q_rest < 1.0 && degenerate_ok) {
    lagrange = d(0);
    g = std::sqrt(1.0 - q_rest) * v.col(0);
    for (int i = 1; i < 3; ++i) {
      if (gap(i) > tiny_gap) g += (c(i) / gap(i)) * v.col(i);
    }
  } else {
    double lo = std::fabs(c(0)), hi = b_norm;
    double t = std::fmin(hi, std::fmax(lo, d(0)));  // L = 0 is the noise-free answer
    bool converged = false;
    for (int iter = 0; iter < 100; ++iter) {
      double hval = 0.0, dh = 0.0;
      for (int i = 0; i < 3; ++i) {
        const double den = gap(i) + t;
        const double w = c(i) * c(i) / (den * den);
        hval += w;
        dh += -2.0 * w / den;
      }
      // psi(t) = 1/sqrt(h) - 1 is close to linear in t: Newton on it, kept in the bracket.
      const double psi = 1.0 / std::sqrt(hval) - 1.0;
      if (psi < 0.0) lo = t; else hi = t;
      const double dpsi = -0.5 * dh / (hval * std::sqrt(hval));
      double next = t - psi / dpsi;
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (std::fabs(next - t) <= 1e-16 * std::fmax(t, 1e-300) || hi - lo <= 1e-16 * hi) {
        t = next;
        converged = true;
        break;
      }
      t = next;
    }
    if (!converged) return Status::kNoConvergence;
    lagrange = d(0) - t;
    g = Vec3::Zero();
    for (int i = 0; i < 3; ++i) g += (c(i) / (gap(i) + t)) * v.col(i);
  }
  const double norm = g.norm();
  if (!(norm > 0.5) || !std::isfinite(norm)) return Status::kNoConvergence;
  out.g_f = g / norm;
  out.g_f_raw = out.g_f;
  out.normal = h;
  out.normal_inverse = h_inv;
  out.unit_norm = true;
  out.condition = condition;
  out.lagrange = lagrange;
  out.cost = ne.cost(out.g_f);
  out.n_stars = ne.n_stars;
  return Status::kOk;
}

}  // namespace dss
