#include "sim/performance_map.hpp"

#include <cmath>

namespace dss::sim {

double NoiseSplit::ratio() const {
  return std::sqrt(incl_m2_per_arcsec2 / star_m2_per_arcsec2);
}

double NoiseSplit::sigma_geo_m(double s_arcsec, double g_arcsec) const {
  return std::sqrt(star_m2_per_arcsec2 * s_arcsec * s_arcsec +
                   incl_m2_per_arcsec2 * g_arcsec * g_arcsec);
}

double NoiseSplit::incl_arcsec_for(double target_m) const {
  return target_m / std::sqrt(2.0 * incl_m2_per_arcsec2);
}

double NoiseSplit::star_arcsec_for(double target_m) const {
  return ratio() * incl_arcsec_for(target_m);
}

NoiseSplit predicted_split(std::span<const Geometry> pool) {
  NoiseSplit s;
  for (const Geometry& g : pool) {
    if (g.status != Status::kOk) continue;
    s.star_m2_per_arcsec2 += g.star_m2_per_arcsec2;
    s.incl_m2_per_arcsec2 += g.incl_m2_per_arcsec2;
    ++s.n;
  }
  if (s.n > 0) {
    s.star_m2_per_arcsec2 /= s.n;
    s.incl_m2_per_arcsec2 /= s.n;
  }
  return s;
}

NoiseSplit empirical_split(std::span<const StepSpec> steps, std::span<const StepResult> results) {
  // Normal equations of the weighted least squares in (a, b).
  Mat2 n = Mat2::Zero();
  Vec2 rhs = Vec2::Zero();
  NoiseSplit s;
  for (std::size_t k = 0; k < steps.size() && k < results.size(); ++k) {
    const StepResult& r = results[k];
    const double pred2 = r.pred_cov_m2.trace();
    if (r.n_fixes == 0 || !(pred2 > 0.0)) continue;
    const double w = 1.0 / pred2;
    const Vec2 x(std::pow(steps[k].sigma_star_rad * kArcsecPerRad, 2),
                 std::pow(steps[k].sigma_incl_rad * kArcsecPerRad, 2));
    const double y = r.emp_cov_m2.trace();
    n += w * w * (x * x.transpose());
    rhs += w * w * y * x;
    ++s.n;
  }
  if (s.n >= 2 && std::fabs(n.determinant()) > 0.0) {
    const Vec2 ab = n.inverse() * rhs;
    s.star_m2_per_arcsec2 = ab(0);
    s.incl_m2_per_arcsec2 = ab(1);
  }
  return s;
}

std::vector<Geometry> draw_pool(const SkySource& sky, const SweepConfig& config,
                                const OrientationSpec& spec, int n, std::uint64_t seed) {
  Xoshiro256pp rng(seed);
  std::vector<Geometry> pool;
  pool.reserve(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) pool.push_back(make_geometry(sky, config, spec, j, rng));
  return pool;
}

std::vector<StepSpec> equal_noise_steps(const SweepConfig& config, int n_steps, double min_m,
                                        double max_m, int n_orientations, int images) {
  std::vector<StepSpec> steps;
  steps.reserve(static_cast<std::size_t>(n_steps));
  for (int k = 0; k < n_steps; ++k) {
    const double t = n_steps > 1 ? static_cast<double>(k) / (n_steps - 1) : 0.0;
    const double sigma = noise_rad_from_m(config, min_m + t * (max_m - min_m));
    steps.push_back(StepSpec{sigma, sigma, n_orientations, images, false});
  }
  return steps;
}

std::vector<StepSpec> grid_steps(int n_per_axis, double min_arcsec, double max_arcsec) {
  std::vector<StepSpec> steps;
  steps.reserve(static_cast<std::size_t>(n_per_axis * n_per_axis));
  auto at = [&](int i) {
    const double t = n_per_axis > 1 ? static_cast<double>(i) / (n_per_axis - 1) : 0.0;
    return min_arcsec * std::pow(max_arcsec / min_arcsec, t) * kRadPerArcsec;
  };
  for (int g = 0; g < n_per_axis; ++g) {
    for (int s = 0; s < n_per_axis; ++s) steps.push_back(StepSpec{at(s), at(g), 1, 1, false});
  }
  return steps;
}

}  // namespace dss::sim
