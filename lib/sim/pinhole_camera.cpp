#include "sim/pinhole_camera.hpp"

#include <cmath>

namespace dss::sim {

double PinholeCamera::full_fov_x_rad() const { return 2.0 * std::atan(tan_half_x()); }
double PinholeCamera::full_fov_y_rad() const { return 2.0 * std::atan(tan_half_y()); }

Vec2 PinholeCamera::pixel_from_direction(const Vec3& s_s) const {
  const double scale = focal_length_m / pixel_pitch_m;
  return {0.5 * width_px + scale * s_s.x() / s_s.z(), 0.5 * height_px + scale * s_s.y() / s_s.z()};
}

Vec3 PinholeCamera::direction_from_pixel(const Vec2& uv) const {
  const double scale = pixel_pitch_m / focal_length_m;
  return Vec3((uv.x() - 0.5 * width_px) * scale, (uv.y() - 0.5 * height_px) * scale, 1.0)
      .normalized();
}

}  // namespace dss::sim
