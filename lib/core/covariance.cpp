#include "core/covariance.hpp"

#include <cmath>

#include "core/frames.hpp"

namespace dss {

Mat3 FrameCovarianceSums::middle(const NoiseModel& noise) const {
  const double var_s = noise.sigma_star_rad * noise.sigma_star_rad;
  const double var_g = noise.sigma_incl_rad * noise.sigma_incl_rad;
  const Mat3 r_g = var_g * (Mat3::Identity() - g_s * g_s.transpose());
  return var_s * star_unit + g_k * r_g * g_k.transpose();
}

Mat3 solve_sensitivity(const GravitySolution& solution) {
  if (!solution.unit_norm) return solution.normal_inverse;
  const Vec3& g = solution.g_f;
  // Tangent basis: any vector not parallel to g, orthonormalised.
  const Vec3 seed = std::fabs(g.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 a = g.cross(seed).normalized();
  const Vec3 c = g.cross(a);
  Eigen::Matrix<double, 3, 2> t;
  t.col(0) = a;
  t.col(1) = c;
  const Mat2 reduced = t.transpose() * (solution.normal - solution.lagrange * Mat3::Identity()) * t;
  return t * reduced.inverse() * t.transpose();
}

Mat3 gravity_covariance(const Mat3& middle, const GravitySolution& solution,
                        const NoiseModel& noise) {
  const Mat3 k = solve_sensitivity(solution);
  const Vec3& g = solution.g_f;
  const double var_floor = noise.sigma_floor_rad * noise.sigma_floor_rad;
  return k * middle * k.transpose() + var_floor * (Mat3::Identity() - g * g.transpose());
}

Mat3 gravity_covariance(const StarBatch& batch, const GravitySolution& solution,
                        const NoiseModel& noise) {
  std::array<FrameCovarianceSums, kMaxFrames> frames;
  for (int k = 0; k < batch.n_frames; ++k)
    frames[static_cast<std::size_t>(k)].g_s = batch.gravity_s[static_cast<std::size_t>(k)];
  for (int i = 0; i < batch.n_stars; ++i) {
    const std::size_t k = batch.frame[static_cast<std::size_t>(i)];
    frames[k].add(batch.star_f.row(i).transpose(), batch.star_s.row(i).transpose(), batch.gamma(i));
  }
  Mat3 middle = Mat3::Zero();
  for (int k = 0; k < batch.n_frames; ++k) middle += frames[static_cast<std::size_t>(k)].middle(noise);
  return gravity_covariance(middle, solution, noise);
}

FixCovariance project_covariance(const Mat3& p_g, const Vec3& g_f, const Ellipsoid& ellipsoid) {
  FixCovariance out;
  out.p_g = p_g;
  const Vec3 g = g_f.normalized();
  const Mat3 proj = Mat3::Identity() - g * g.transpose();  // eq. 49 with A = [a b] orthonormal
  out.p_proj = proj * p_g * proj.transpose();
  // Local north and east unit vectors: the tangent plane's natural basis. An error dg moves
  // the "up" direction -g by -dg: d(lat) = -north . dg, cos(lat) d(lon) = -east . dg.
  const GeoAngles ll = lat_lon_from_gravity_f(g);
  const Mat3 c_ft = c_ft_from_lat_lon(ll.lat_rad, ll.lon_rad);
  Eigen::Matrix<double, 3, 2> a = c_ft.leftCols<2>();
  const Mat2 cov_rad2 = a.transpose() * p_g * a;
  const double tr = cov_rad2.trace();
  const double det = cov_rad2.determinant();
  const double disc = std::sqrt(std::fmax(0.0, 0.25 * tr * tr - det));
  out.l1 = 0.5 * tr + disc;
  out.l2 = std::fmax(0.0, 0.5 * tr - disc);
  out.sigma_geo_rad = std::sqrt(std::fmax(0.0, tr));
  const Vec2 radius(meridian_radius_m(ellipsoid, ll.lat_rad),
                    prime_vertical_radius_m(ellipsoid, ll.lat_rad));
  out.cov_north_east_m2 = radius.asDiagonal() * cov_rad2 * radius.asDiagonal();
  out.sigma_geo_m = std::sqrt(std::fmax(0.0, out.cov_north_east_m2.trace()));
  return out;
}

bool noise_valid(const NoiseModel& n) {
  return std::isfinite(n.sigma_star_rad) && std::isfinite(n.sigma_incl_rad) &&
         std::isfinite(n.sigma_floor_rad) && n.sigma_star_rad >= 0.0 && n.sigma_incl_rad >= 0.0 &&
         n.sigma_floor_rad >= 0.0;
}

Status fix_covariance(const StarBatch& batch, const GravitySolution& solution,
                      const NoiseModel& noise, const Ellipsoid& ellipsoid, FixCovariance& out) {
  if (!noise_valid(noise)) {
    return Status::kInvalidInput;
  }
  out = project_covariance(gravity_covariance(batch, solution, noise), solution.g_f, ellipsoid);
  return Status::kOk;
}

}  // namespace dss
