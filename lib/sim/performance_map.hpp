#pragma once
// The performance map of paper Fig. 10 and what is read off it. The covariance is linear in the
// two noise variances: sigma_geo^2 = a sigma_s^2 + b sigma_g^2, with a and b the mean unit-noise
// contributions over the orientations. The line of equal contribution is sigma_s = k sigma_g with
// k = sqrt(b / a) (paper eq. 63-64), and the cheapest sensor pair for a target accuracy D lies
// on it: sigma_g = D / sqrt(2 b), sigma_s = k sigma_g.
#include <span>
#include <vector>

#include "sim/montecarlo.hpp"

namespace dss::sim {

struct NoiseSplit {
  double star_m2_per_arcsec2 = 0.0;  // a
  double incl_m2_per_arcsec2 = 0.0;  // b
  int n = 0;                          // geometries (or map points) it is made from

  double ratio() const;  // k = sqrt(b / a)
  // sigma_geo (m) for the given sensor noises (arcsec).
  double sigma_geo_m(double sigma_star_arcsec, double sigma_incl_arcsec) const;
  // The pair on the line of equal contribution that gives sigma_geo = target_m.
  double star_arcsec_for(double target_m) const;
  double incl_arcsec_for(double target_m) const;
};

// a and b predicted by the covariance model: the means over the usable geometries.
NoiseSplit predicted_split(std::span<const Geometry> pool);

// a and b fitted to the empirical second moments of a map, by least squares on
// emp_geo^2 = a sigma_s^2 + b sigma_g^2 with every point weighted by 1 / pred_geo^2 (each
// point counts by its relative error, so the small-noise corner is not swamped).
NoiseSplit empirical_split(std::span<const StepSpec> steps, std::span<const StepResult> results);

// `n` geometries drawn from `spec` (random headings), for a map or a split.
std::vector<Geometry> draw_pool(const SkySource& sky, const SweepConfig& config,
                                const OrientationSpec& spec, int n, std::uint64_t seed);

// Steps of equal angular noise sigma_s = sigma_g, `n_steps` equivalent ground distances evenly
// from min_m to max_m (paper Fig. 7: 6 m ... 1.8 km in 300 steps).
std::vector<StepSpec> equal_noise_steps(const SweepConfig& config, int n_steps, double min_m,
                                        double max_m, int n_orientations, int images);

// A grid of (sigma_s, sigma_g), each axis log-spaced over [min, max] arcsec, star noise varying
// fastest; one image per orientation of a shared pool.
std::vector<StepSpec> grid_steps(int n_per_axis, double min_arcsec, double max_arcsec);

}  // namespace dss::sim
