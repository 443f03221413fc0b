#pragma once
// Elevation-only solve for the gravity vector in the planet frame (paper §2.4):
//   unconstrained (L = 0, eq. 25): g* = (S_F^T S_F)^-1 S_F^T gamma~, with a checked 3x3 inverse;
//   unit-norm (eq. 17-22): the exact global minimum of |S_F g - gamma~|^2 on |g| = 1, from the
//   eigen-decomposition of S_F^T S_F and the secular equation (the paper's iteration on L could
//   stall in local minima; this cannot).
#include "core/star_batch.hpp"
#include "core/status.hpp"
#include "core/types.hpp"

namespace dss {

struct SolveOptions {
  // Largest 1-norm condition number of S_F^T S_F accepted; beyond it the solve fails with
  // kIllConditioned. A policy, not a numerical limit: ten stars within 7 deg of the boresight
  // give ~5e2, within 1 deg ~2e4, within 0.1 deg ~1e6; coplanar or repeated stars give infinity.
  // Near 1e6 a fix is already poor (30 deg tilt: sigma_geo 12-25 km at 4e4-2e5) and beyond it
  // fragile: the solve amplifies inconsistencies the noise model does not hold (astrometric
  // model, timing) by the condition. With the former limit 1e10, noise-free ERFA frames near the
  // zenith gave 77 m at 3e6 but 116 km at 8e7 with a reported 243 m (scripts/condition-study).
  double max_condition = 1e6;
};

struct GravitySolution {
  Vec3 g_f = Vec3::Zero();         // the solution, normalised to unit length
  Vec3 g_f_raw = Vec3::Zero();     // as solved (S+ gamma, or the constrained g, already unit)
  Mat3 normal = Mat3::Zero();          // S_F^T S_F
  Mat3 normal_inverse = Mat3::Zero();  // (S_F^T S_F)^-1: reused by the covariance
  bool unit_norm = false;              // from the constrained solve (eq. 17-22)
  double condition = 0.0;          // 1-norm condition number of S_F^T S_F
  double lagrange = 0.0;           // L of eq. 17 (0 for the unconstrained solve)
  double cost = 0.0;               // |S_F g - gamma~|^2 at g_f_raw
  int n_stars = 0;
};

// The sums a solve needs: H = S_F^T S_F, b = S_F^T gamma~ and gamma~^T gamma~ (for the cost).
// Sums of frames add: a pool is the sum of its frames' normal equations.
struct NormalEquations {
  Mat3 h = Mat3::Zero();
  Vec3 b = Vec3::Zero();
  double gamma_sq = 0.0;
  int n_stars = 0;
  void add(const Vec3& s_f, double gamma) {
    h.noalias() += s_f * s_f.transpose();
    b += gamma * s_f;
    gamma_sq += gamma * gamma;
    ++n_stars;
  }
  NormalEquations& operator+=(const NormalEquations& o) {
    h += o.h;
    b += o.b;
    gamma_sq += o.gamma_sq;
    n_stars += o.n_stars;
    return *this;
  }
  // |S_F g - gamma~|^2 from the sums.
  double cost(const Vec3& g) const { return gamma_sq - 2.0 * b.dot(g) + g.dot(h * g); }
};

// eq. 25. On failure `out` is left untouched.
Status solve_gravity(const StarBatch& batch, const SolveOptions& options, GravitySolution& out);

// eq. 17-22 solved exactly. On failure `out` is left untouched.
Status solve_gravity_unit_norm(const StarBatch& batch, const SolveOptions& options,
                               GravitySolution& out);

// The same two solves from accumulated normal equations (any number of stars and frames).
Status solve_gravity(const NormalEquations& ne, const SolveOptions& options, GravitySolution& out);
Status solve_gravity_unit_norm(const NormalEquations& ne, const SolveOptions& options,
                               GravitySolution& out);

// Cost |S_F g - gamma~|^2 for any g (for tests and diagnostics).
double elevation_cost(const StarBatch& batch, const Vec3& g_f);

// Elevation residual of star i (eq. 14) for gravity g_f.
inline double elevation_residual(const StarBatch& batch, int i, const Vec3& g_f) {
  return batch.gamma(i) - batch.star_f.row(i).dot(g_f.transpose());
}

// RMS of the residuals as angles, delta_eps_i = -e_i / cos(eps_i) (docs/conventions.md), in radians.
double rms_residual_rad(const StarBatch& batch, const Vec3& g_f);

}  // namespace dss
