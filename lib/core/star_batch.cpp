#include "core/star_batch.hpp"

#include <cmath>

namespace dss {

Status StarBatch::reset(int stars, int frames) {
  if (stars < 0 || frames < 1) return Status::kInvalidInput;
  if (stars > kMaxStars || frames > kMaxFrames) return Status::kTooManyStars;
  n_stars = stars;
  n_frames = frames;
  star_f.resize(stars, 3);
  star_s.resize(stars, 3);
  return Status::kOk;
}

namespace {
bool unit_and_finite(const Vec3& v) {
  if (!v.allFinite()) return false;
  return std::fabs(v.squaredNorm() - 1.0) < 2e-6;
}
}  // namespace

Status StarBatch::validate() const {
  if (n_stars > kMaxStars || n_frames > kMaxFrames || n_frames < 1) return Status::kTooManyStars;
  if (star_f.rows() != n_stars || star_s.rows() != n_stars) return Status::kInvalidInput;
  for (int k = 0; k < n_frames; ++k) {
    if (!unit_and_finite(gravity_s[static_cast<std::size_t>(k)])) return Status::kInvalidInput;
  }
  for (int i = 0; i < n_stars; ++i) {
    if (!unit_and_finite(star_f.row(i).transpose()) || !unit_and_finite(star_s.row(i).transpose())) {
      return Status::kInvalidInput;
    }
    if (frame[static_cast<std::size_t>(i)] >= n_frames) return Status::kInvalidInput;
  }
  if (n_stars < 3) return Status::kTooFewStars;
  return Status::kOk;
}

}  // namespace dss
