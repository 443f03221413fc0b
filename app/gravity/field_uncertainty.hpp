#pragma once
// The uncertainty of a model's deflection of the vertical, per component (north or east), as a
// global mean: a deflection (total, both components) of degree n has the mean square
// n (n + 1) c_n over the sphere for a potential degree variance c_n (dimensionless, fully
// normalized, at the reference radius); each component carries half of it.
// - commission: c_n from the coefficients' formal sigmas, n = 2 .. N;
// - omission: Kaula's rule, coefficients of rms K / n^2 (c_n = (2n + 1) K^2 / n^4), summed from
//   N + 1 to the degree of a 1 km half-wavelength (pi R / 1 km), where a rover's deflection is
//   still a property of its site rather than of the rock under its wheels.
#include "gravity/sha_model.hpp"

namespace dss::gravity {

inline constexpr double kOmissionHalfWavelengthM = 1000.0;

// Kaula's constant K of the model's own coefficients: sqrt of the mean over n in [lo, hi] of
// n^4 c_n / (2n + 1).
double kaula_constant(const ShaModel& model, int n_lo, int n_hi);

// Per component, radians.
double commission_sigma_rad(const ShaModel& model, int max_degree);
double omission_sigma_rad(double kaula, int from_degree, double radius_m);

}  // namespace dss::gravity
