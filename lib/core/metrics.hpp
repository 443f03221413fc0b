#pragma once
// Calibration error metrics of paper §4.3 (eq. 57-60), allocation-free: the caller passes the
// fixes and a scratch table for the per-orientation means. J_ll is the great-circle angle in
// the stable atan2 form (geodesy.hpp); metres use the Gaussian mean radius at the true site.
#include <cstdint>
#include <span>

#include "core/geodesy.hpp"
#include "core/status.hpp"

namespace dss {

struct PositionFix {
  double lat_rad = 0.0;
  double lon_rad = 0.0;
  std::int32_t orientation = 0;  // fixes with equal ids were taken at one orientation
};

struct OrientationMean {  // scratch for compute_metrics
  std::int32_t orientation = 0;
  int count = 0;
  Vec3 sum_up = Vec3::Zero();  // sum of the fixes' up unit vectors
};

struct CalibrationMetrics {
  double sigma_w_rad = 0.0;  // eq. 58: within orientation
  double sigma_b_rad = 0.0;  // eq. 59: between orientations (their means vs truth)
  double sigma_t_rad = 0.0;  // eq. 60: total
  double sigma_w_m = 0.0, sigma_b_m = 0.0, sigma_t_m = 0.0;
  int n_fixes = 0;
  int n_orientations = 0;
};

// eq. 57 (stable form).
inline double j_ll_rad(double lon_rad, double lon_star_rad, double lat_rad, double lat_star_rad) {
  return great_circle_rad(lat_rad, lon_rad, lat_star_rad, lon_star_rad);
}

// Fails with kNoData for no fixes and kTooManyStars when there are more orientations than
// scratch entries. The mean position of an orientation is the normalised mean of its fixes' up
// vectors (the same as the mean of latitude and longitude for small spreads, and sound across
// the antimeridian).
Status compute_metrics(std::span<const PositionFix> fixes, double true_lat_rad,
                       double true_lon_rad, const Ellipsoid& ellipsoid,
                       std::span<OrientationMean> scratch, CalibrationMetrics& out);

}  // namespace dss
