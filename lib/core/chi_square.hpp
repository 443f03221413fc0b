#pragma once
// Distribution functions the integrity test needs, allocation-free and bounded in work: the
// regularized lower incomplete gamma P(a, x) (chi-square CDF), its quantile by bisection, and the
// standard normal quantile (Acklam's rational approximation refined by one Halley step).
namespace dss {

// P(a, x) = gamma(a, x) / Gamma(a) for a > 0, x >= 0 (series below a + 1, continued fraction
// above). Relative error ~1e-14.
double regularized_gamma_p(double a, double x);

// P(chi-square with dof degrees of freedom <= x).
inline double chi_square_cdf(double x, int dof) { return regularized_gamma_p(0.5 * dof, 0.5 * x); }

// The x with P(chi2_dof > x) = p_exceed (0 < p_exceed < 1, dof >= 1): the detection threshold
// for a false-alarm probability p_exceed.
double chi_square_threshold(int dof, double p_exceed);

// The z with Phi(z) = p, 0 < p < 1.
double normal_quantile(double p);

// 1 - Phi(z), accurate in the far tail.
double normal_upper_tail(double z);

}  // namespace dss
