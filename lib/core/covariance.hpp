#pragma once
// Covariance of the solved gravity vector (paper §2.5, eq. 46-52), O(N) and without any N x N
// matrix:
//   P = H^-1 [ sum_i p_i s_F,i s_F,i^T + sum_k G_k R_gS,k G_k^T ] H^-1,   H = S_F^T S_F,
// where p_i = g_S^T R_s,i g_S = sigma_s^2 (1 - (s_S,i . g_S)^2) is the star term (eq. 39, 48),
// G_k = sum_{i in frame k} s_F,i s_S,i^T carries frame k's inclinometer error (eq. 46's
// S+ S_S C_SA), and R_gS = C_SA R_g C_SA^T = sigma_g^2 (I - g_S g_S^T) (eq. 47).
// Projected onto the tangent plane (eq. 49-51) in local north/east, converted to metres with
// the ellipsoid's radii of curvature, sigma_geo = sqrt(l1 + l2) (eq. 52).
#include "core/defaults.hpp"
#include "core/elevation_solver.hpp"
#include "core/geodesy.hpp"
#include "core/star_batch.hpp"
#include "core/status.hpp"
#include "core/types.hpp"

namespace dss {

struct NoiseModel {
  double sigma_star_rad = defaults::kSigmaStarArcsec * kRadPerArcsec;  // per-axis star direction noise (sigma_s Delta / f)
  double sigma_incl_rad = defaults::kSigmaInclArcsec * kRadPerArcsec;  // per-axis inclinometer noise sigma_g
};

struct FixCovariance {
  Mat3 p_g = Mat3::Zero();           // eq. 46: covariance of g_F*, dimensionless^2
  Mat3 p_proj = Mat3::Zero();        // eq. 51: projected onto the plane normal to g_F*
  double l1 = 0.0, l2 = 0.0;         // non-zero eigenvalues of p_proj (rad^2), l1 >= l2
  double sigma_geo_rad = 0.0;        // sqrt(l1 + l2)
  Mat2 cov_north_east_m2 = Mat2::Zero();  // north/east covariance on the ground
  double sigma_geo_m = 0.0;          // sqrt(trace(cov_north_east_m2))
};

// P (eq. 46) for a solved batch. Needs `solution.normal_inverse` from either solver.
Mat3 gravity_covariance(const StarBatch& batch, const GravitySolution& solution,
                        const NoiseModel& noise);

// Projection of P onto the tangent plane at g_f and its conversion to metres (eq. 49-52).
FixCovariance project_covariance(const Mat3& p_g, const Vec3& g_f, const Ellipsoid& ellipsoid);

// Both of the above. Fails only on invalid noise figures (negative or non-finite).
Status fix_covariance(const StarBatch& batch, const GravitySolution& solution,
                      const NoiseModel& noise, const Ellipsoid& ellipsoid, FixCovariance& out);

}  // namespace dss
