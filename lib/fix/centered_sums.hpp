#pragma once
// Weighted least-squares sums about a reference solution g_ref, so that the cost stays exact to
// rounding: with r_i = gamma_i - s_i^T g_ref (small), sum w (gamma - s^T g)^2 =
// c - 2 b^T d + d^T H d for d = g - g_ref, with H = sum w s s^T, b = sum w r s, c = sum w r^2.
// The uncentred form (b + H g_ref) feeds the solvers. Sums about different references add after
// recentring one onto the other's reference.
#include "core/elevation_solver.hpp"
#include "core/types.hpp"

namespace dss::fix {

struct CenteredSums {
  Mat3 h = Mat3::Zero();
  Vec3 b = Vec3::Zero();
  double c = 0.0;
  Vec3 ref = Vec3::Zero();
  int n = 0;

  void add(const Vec3& s, double gamma, double w) {
    const double r = gamma - s.dot(ref);
    h.noalias() += w * (s * s.transpose());
    b += (w * r) * s;
    c += w * r * r;
    ++n;
  }
  double cost(const Vec3& g) const {
    const Vec3 d = g - ref;
    return c - 2.0 * b.dot(d) + d.dot(h * d);
  }
  // The same sums about another reference.
  void recentre(const Vec3& new_ref) {
    const Vec3 d = new_ref - ref;
    c = cost(new_ref);
    b -= h * d;
    ref = new_ref;
  }
  CenteredSums& operator+=(CenteredSums o) {
    if (n == 0) {
      *this = o;
      return *this;
    }
    o.recentre(ref);
    h += o.h;
    b += o.b;
    c += o.c;
    n += o.n;
    return *this;
  }
  // The normal equations of the solvers (gamma_sq unused by them: the cost comes from cost()).
  NormalEquations normal() const {
    NormalEquations ne;
    ne.h = h;
    ne.b = b + h * ref;
    ne.n_stars = n;
    return ne;
  }
};

// The minimum of the weighted cost (unconstrained, or on |g| = 1) and its value; false when the
// weighted normal matrix is singular.
bool minimise(const CenteredSums& s, bool unit_norm, double& cost);

}  // namespace dss::fix
