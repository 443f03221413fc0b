#include "gravity/field_uncertainty.hpp"

#include <cmath>

#include "core/types.hpp"

namespace dss::gravity {

double kaula_constant(const ShaModel& model, int n_lo, int n_hi) {
  double sum = 0.0;
  int count = 0;
  for (int n = n_lo; n <= n_hi && n <= model.degree; ++n, ++count) {
    const double nn = n;
    sum += nn * nn * nn * nn * model.degree_variance(n) / (2.0 * nn + 1.0);
  }
  return count > 0 ? std::sqrt(sum / count) : 0.0;
}

double commission_sigma_rad(const ShaModel& model, int max_degree) {
  double var = 0.0;
  for (int n = 2; n <= max_degree && n <= model.degree; ++n)
    var += static_cast<double>(n) * (n + 1) * model.sigma_degree_variance(n);
  return std::sqrt(0.5 * var);
}

double omission_sigma_rad(double kaula, int from_degree, double radius_m) {
  const int to_degree = static_cast<int>(std::lround(kPi * radius_m / kOmissionHalfWavelengthM));
  double var = 0.0;
  for (int n = from_degree + 1; n <= to_degree; ++n) {
    const double nn = n;
    var += nn * (nn + 1.0) * (2.0 * nn + 1.0) * kaula * kaula / (nn * nn * nn * nn);
  }
  return std::sqrt(0.5 * var);
}

}  // namespace dss::gravity
