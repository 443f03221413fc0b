#pragma once
// The star tracker as a pinhole camera (paper Table 6; docs/architecture.md): a detector of
// width_px x height_px pixels of pixel_pitch_m behind a lens of focal_length_m, boresight +z_S,
// detector x along x_S. The defaults are the ST-16RT's: 2592 x 1944 px, 2.2 um, 16 mm, which give
// a 20.2 deg x 15.2 deg field (the paper's "15 deg").
#include <cmath>

#include "core/types.hpp"

namespace dss::sim {

struct PinholeCamera {
  int width_px = 2592;
  int height_px = 1944;
  double pixel_pitch_m = 2.2e-6;
  double focal_length_m = 16e-3;

  // Half the detector extent over the focal length: tan of the half field along x_S and y_S.
  double tan_half_x() const { return 0.5 * width_px * pixel_pitch_m / focal_length_m; }
  double tan_half_y() const { return 0.5 * height_px * pixel_pitch_m / focal_length_m; }
  double full_fov_x_rad() const;
  double full_fov_y_rad() const;

  // True when the direction s_s (F_S, any positive length) images onto the detector.
  bool in_field(const Vec3& s_s) const {
    if (!(s_s.z() > 0.0)) return false;
    return std::abs(s_s.x()) <= tan_half_x() * s_s.z() && std::abs(s_s.y()) <= tan_half_y() * s_s.z();
  }

  // Pixel coordinates (origin at the detector's corner, x along x_S) of a direction in the field.
  Vec2 pixel_from_direction(const Vec3& s_s) const;
  // The unit direction in F_S that images at pixel (u, v).
  Vec3 direction_from_pixel(const Vec2& uv) const;
};

}  // namespace dss::sim
