#include "core/checked_inverse.hpp"

#include <cmath>

namespace dss {

namespace {
double norm1(const Mat3& m) { return m.cwiseAbs().colwise().sum().maxCoeff(); }
}  // namespace

Status checked_inverse_3x3(const Mat3& a, double max_condition, Mat3& inverse, double& condition) {
  if (!a.allFinite()) return Status::kInvalidInput;
  Mat3 adj;
  adj(0, 0) = a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1);
  adj(0, 1) = a(0, 2) * a(2, 1) - a(0, 1) * a(2, 2);
  adj(0, 2) = a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1);
  adj(1, 0) = a(1, 2) * a(2, 0) - a(1, 0) * a(2, 2);
  adj(1, 1) = a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0);
  adj(1, 2) = a(0, 2) * a(1, 0) - a(0, 0) * a(1, 2);
  adj(2, 0) = a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0);
  adj(2, 1) = a(0, 1) * a(2, 0) - a(0, 0) * a(2, 1);
  adj(2, 2) = a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0);
  const double det = a(0, 0) * adj(0, 0) + a(0, 1) * adj(1, 0) + a(0, 2) * adj(2, 0);
  const double norm_a = norm1(a);
  // Compare against the scale of the matrix so the test is unit free.
  // (A determinant that overflowed would give a zero "inverse" with condition 0.)
  if (!(std::fabs(det) > 0.0) || !std::isfinite(det) || !(norm_a > 0.0)) return Status::kIllConditioned;
  // Rank <= 1 (e.g. one star repeated): the adjugate is then rounding noise too, and the quotient
  // adj / det an arbitrary, possibly small, matrix. |adj| ~ s1 s2 and |A|^2 ~ s1^2, so this
  // rejects s2 / s1 below ~1 / max_condition; for a symmetric positive A such a matrix is beyond
  // the condition limit anyway (|A|_1 |det| <= |adj|_1^2), so nothing acceptable is lost.
  if (!(norm1(adj) * max_condition > norm_a * norm_a)) return Status::kIllConditioned;
  const Mat3 inv = adj / det;
  const double cond = norm_a * norm1(inv);
  if (!std::isfinite(cond) || !(cond <= max_condition)) return Status::kIllConditioned;
  inverse = inv;
  condition = cond;
  return Status::kOk;
}

}  // namespace dss
