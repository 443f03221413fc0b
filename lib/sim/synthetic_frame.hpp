#pragma once
// A synthetic star-tracker + inclinometer frame at a known site and attitude, made directly from
// the measurement model (no astronomy): random star directions inside the tracker's field,
// true catalog directions s_F = C_FS s_S, and noisy measurements. Host only (uses <random>).
#include <random>

#include "core/star_batch.hpp"
#include "core/types.hpp"

namespace dss::sim {

struct SyntheticScene {
  double lat_rad = 0.0;
  double lon_rad = 0.0;
  double heading_rad = 0.0;     // azimuth of the inclinometer x axis
  double beta_rad = 0.0;        // inclinometer tilt (eq. 9-10): C_AL = R1(gamma) R2(beta)
  double gamma_rad = 0.0;
  Mat3 c_sa = Mat3::Identity();  // F_A -> F_S
  double half_fov_x_rad = 10.1 * kRadPerDeg;  // 2592 x 2.2 um / 16 mm -> 20.2 deg full width
  double half_fov_y_rad = 7.6 * kRadPerDeg;   // 1944 x 2.2 um / 16 mm -> 15.2 deg full height
  double sigma_star_rad = 0.0;  // per-axis star direction noise
  double sigma_incl_rad = 0.0;  // per-axis inclinometer angle noise
};

struct SyntheticTruth {
  Vec3 g_f = Vec3::Zero();  // true gravity in F_F
  Vec3 g_a = Vec3::Zero();  // true gravity in F_A
  Mat3 c_fs = Mat3::Identity();
};

// C_FS of the scene (F_S -> F_F).
Mat3 scene_c_fs(const SyntheticScene& scene);

// Appends nothing: writes frame `frame_index` of `batch` with `n_stars` stars starting at row
// `first_row`. The batch must already be reset to its final size.
SyntheticTruth fill_synthetic_frame(const SyntheticScene& scene, int first_row, int n_stars,
                                    int frame_index, std::mt19937_64& rng, StarBatch& batch);

// A one-frame batch.
SyntheticTruth make_synthetic_batch(const SyntheticScene& scene, int n_stars,
                                    std::mt19937_64& rng, StarBatch& batch);

// A unit vector perturbed by isotropic tangent-plane noise of sigma_rad per axis.
Vec3 perturb_direction(const Vec3& v, double sigma_rad, std::mt19937_64& rng);

}  // namespace dss::sim
