#include "core/covariance.hpp"

#include <cmath>

#include "core/frames.hpp"

namespace dss {

Mat3 gravity_covariance(const StarBatch& batch, const GravitySolution& solution,
                        const NoiseModel& noise) {
  const double var_s = noise.sigma_star_rad * noise.sigma_star_rad;
  const double var_g = noise.sigma_incl_rad * noise.sigma_incl_rad;
  Mat3 star_term = Mat3::Zero();
  std::array<Mat3, kMaxFrames> g_k;
  for (int k = 0; k < batch.n_frames; ++k) g_k[static_cast<std::size_t>(k)].setZero();
  for (int i = 0; i < batch.n_stars; ++i) {
    const Vec3 s_f = batch.star_f.row(i).transpose();
    const Vec3 s_s = batch.star_s.row(i).transpose();
    const std::size_t k = batch.frame[static_cast<std::size_t>(i)];
    const double sg = s_s.dot(batch.gravity_s[k]);
    const double p_i = var_s * (1.0 - sg * sg);
    star_term.noalias() += p_i * (s_f * s_f.transpose());
    g_k[k].noalias() += s_f * s_s.transpose();
  }
  Mat3 middle = star_term;
  for (int k = 0; k < batch.n_frames; ++k) {
    const std::size_t kk = static_cast<std::size_t>(k);
    const Vec3& g_s = batch.gravity_s[kk];
    const Mat3 r_g = var_g * (Mat3::Identity() - g_s * g_s.transpose());
    middle.noalias() += g_k[kk] * r_g * g_k[kk].transpose();
  }
  const Mat3& h_inv = solution.normal_inverse;
  return h_inv * middle * h_inv;  // H^-1 is symmetric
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

Status fix_covariance(const StarBatch& batch, const GravitySolution& solution,
                      const NoiseModel& noise, const Ellipsoid& ellipsoid, FixCovariance& out) {
  if (!std::isfinite(noise.sigma_star_rad) || !std::isfinite(noise.sigma_incl_rad) ||
      noise.sigma_star_rad < 0.0 || noise.sigma_incl_rad < 0.0) {
    return Status::kInvalidInput;
  }
  out = project_covariance(gravity_covariance(batch, solution, noise), solution.g_f, ellipsoid);
  return Status::kOk;
}

}  // namespace dss
