#include "sim/synthetic_frame.hpp"

#include <cmath>

#include "core/frames.hpp"
#include "core/inclinometer_model.hpp"

namespace dss::sim {

Mat3 scene_c_fs(const SyntheticScene& s) {
  const Mat3 c_fn = c_fn_from_angles(s.lon_rad, s.lat_rad, s.heading_rad);
  const Mat3 c_an = c_al_from_tilt({s.beta_rad, s.gamma_rad}) * c_ln_nominal();
  const Mat3 c_fa = c_fn * c_an.transpose();
  return c_fa * s.c_sa.transpose();
}

Vec3 perturb_direction(const Vec3& v, double sigma_rad, std::mt19937_64& rng) {
  if (sigma_rad <= 0.0) return v;
  std::normal_distribution<double> n(0.0, sigma_rad);
  // Any orthonormal pair spanning the tangent plane: the noise is isotropic within it.
  const Vec3 helper = std::fabs(v.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 a = v.cross(helper).normalized();
  const Vec3 b = v.cross(a);
  return (v + n(rng) * a + n(rng) * b).normalized();
}

SyntheticTruth fill_synthetic_frame(const SyntheticScene& s, int first_row, int n_stars,
                                    int frame_index, std::mt19937_64& rng, StarBatch& batch) {
  SyntheticTruth truth;
  truth.c_fs = scene_c_fs(s);
  truth.g_f = gravity_f_from_lat_lon(s.lat_rad, s.lon_rad);
  const Mat3 c_fa = truth.c_fs * s.c_sa;
  truth.g_a = c_fa.transpose() * truth.g_f;

  std::uniform_real_distribution<double> ux(-std::tan(s.half_fov_x_rad), std::tan(s.half_fov_x_rad));
  std::uniform_real_distribution<double> uy(-std::tan(s.half_fov_y_rad), std::tan(s.half_fov_y_rad));
  for (int i = 0; i < n_stars; ++i) {
    const Vec3 s_s = Vec3(ux(rng), uy(rng), 1.0).normalized();
    const Vec3 s_f = truth.c_fs * s_s;
    batch.set_star(first_row + i, s_f, perturb_direction(s_s, s.sigma_star_rad, rng), frame_index);
  }
  double tx = 0.0, ty = 0.0;
  angles_from_gravity_a(truth.g_a, tx, ty);
  std::normal_distribution<double> ng(0.0, 1.0);
  const double sig = s.sigma_incl_rad;
  Vec3 g_a_meas;
  const Status st = gravity_a_from_angles(tx + sig * ng(rng), ty + sig * ng(rng), g_a_meas);
  if (st != Status::kOk) g_a_meas = truth.g_a;  // tilts here stay far inside the model's range
  batch.set_gravity(frame_index, s.c_sa * g_a_meas);
  return truth;
}

SyntheticTruth make_synthetic_batch(const SyntheticScene& scene, int n_stars,
                                    std::mt19937_64& rng, StarBatch& batch) {
  batch.reset(n_stars, 1);
  return fill_synthetic_frame(scene, 0, n_stars, 0, rng, batch);
}

}  // namespace dss::sim
