#pragma once
// One solve's worth of measurements: N stars from one frame or pooled from several frames.
// Star i has its catalog direction s_F,i (airless, aberrated, in F_F), its measured airless
// direction s~_S,i (in F_S), and belongs to frame k whose gravity measurement g~_S,k = C_SA g~_A,k
// enters every star of that frame (eq. 16, 19). Inline storage: no heap.
#include <array>
#include <cstdint>

#include "core/dss_assert.hpp"
#include "core/status.hpp"
#include "core/types.hpp"

namespace dss {

struct StarBatch {
  int n_stars = 0;
  int n_frames = 0;
  StarMatrix star_f;                            // row i: s_F,i
  StarMatrix star_s;                            // row i: s~_S,i
  std::array<std::uint8_t, kMaxStars> frame{};  // frame index of star i
  std::array<Vec3, kMaxFrames> gravity_s{};     // g~_S,k

  StarBatch() : star_f(0, 3), star_s(0, 3) {}

  // Empties the batch and fixes its size; rows are then filled with set_star.
  Status reset(int stars, int frames);
  void set_star(int i, const Vec3& s_f, const Vec3& s_s, int frame_index) {
    DSS_ASSERT(i >= 0 && i < n_stars && frame_index >= 0 && frame_index < n_frames, i);
    star_f.row(i) = s_f.transpose();
    star_s.row(i) = s_s.transpose();
    frame[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(frame_index);
  }
  void set_gravity(int frame_index, const Vec3& g_s) {
    DSS_ASSERT(frame_index >= 0 && frame_index < n_frames, frame_index);
    gravity_s[static_cast<std::size_t>(frame_index)] = g_s;
  }

  // gamma_i = s~_S,i . g~_S,frame(i) (eq. 19).
  double gamma(int i) const {
    return star_s.row(i).dot(gravity_s[frame[static_cast<std::size_t>(i)]].transpose());
  }

  // Every vector finite and of unit norm (to 1e-6), frame indices in range, sizes in range.
  Status validate() const;
};

}  // namespace dss
