#include "core/metrics.hpp"

#include <cmath>

#include "core/frames.hpp"

namespace dss {

namespace {
Vec3 up_from(double lat_rad, double lon_rad) { return -gravity_f_from_lat_lon(lat_rad, lon_rad); }
}  // namespace

Status compute_metrics(std::span<const PositionFix> fixes, double true_lat_rad,
                       double true_lon_rad, const Ellipsoid& ellipsoid,
                       std::span<OrientationMean> scratch, CalibrationMetrics& out) {
  if (fixes.empty()) return Status::kNoData;
  std::size_t n_orient = 0;
  for (const PositionFix& f : fixes) {
    if (!std::isfinite(f.lat_rad) || !std::isfinite(f.lon_rad)) return Status::kInvalidInput;
    std::size_t k = 0;
    while (k < n_orient && scratch[k].orientation != f.orientation) ++k;
    if (k == n_orient) {
      if (n_orient == scratch.size()) return Status::kTooManyStars;
      scratch[k] = OrientationMean{f.orientation, 0, Vec3::Zero()};
      ++n_orient;
    }
    scratch[k].count += 1;
    scratch[k].sum_up += up_from(f.lat_rad, f.lon_rad);
  }
  double sum_w = 0.0, sum_t = 0.0, sum_b = 0.0;
  for (std::size_t k = 0; k < n_orient; ++k) {
    const GeoAngles mean = lat_lon_from_gravity_f(-scratch[k].sum_up);
    const double jb = j_ll_rad(mean.lon_rad, true_lon_rad, mean.lat_rad, true_lat_rad);
    sum_b += jb * jb;
  }
  for (const PositionFix& f : fixes) {
    std::size_t k = 0;
    while (scratch[k].orientation != f.orientation) ++k;
    const GeoAngles mean = lat_lon_from_gravity_f(-scratch[k].sum_up);
    const double jw = j_ll_rad(f.lon_rad, mean.lon_rad, f.lat_rad, mean.lat_rad);
    const double jt = j_ll_rad(f.lon_rad, true_lon_rad, f.lat_rad, true_lat_rad);
    sum_w += jw * jw;
    sum_t += jt * jt;
  }
  const double n = static_cast<double>(fixes.size());
  out.sigma_w_rad = std::sqrt(sum_w / n);
  out.sigma_b_rad = std::sqrt(sum_b / static_cast<double>(n_orient));
  out.sigma_t_rad = std::sqrt(sum_t / n);
  const double r = mean_radius_m(ellipsoid, true_lat_rad);
  out.sigma_w_m = r * out.sigma_w_rad;
  out.sigma_b_m = r * out.sigma_b_rad;
  out.sigma_t_m = r * out.sigma_t_rad;
  out.n_fixes = static_cast<int>(fixes.size());
  out.n_orientations = static_cast<int>(n_orient);
  return Status::kOk;
}

}  // namespace dss
