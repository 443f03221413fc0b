#pragma once
// Where simulated star fields come from. A sky source answers one question: which are the
// `max_stars` brightest stars (V <= mag_limit) that image onto the camera's detector at attitude
// C_SI? Two sources implement it: a synthetic sky (uniform on the sphere, star counts per
// magnitude as on the real sky) and the star catalog. Host only.
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "core/types.hpp"
#include "sim/pinhole_camera.hpp"

namespace dss::sim {

struct SkyStar {
  std::uint32_t id = 0;
  Vec3 dir_i = Vec3::UnitZ();  // unit vector in F_I (ICRS, J2000)
  double v_mag = 0.0;
};

struct FieldStar {
  std::uint32_t id = 0;
  Vec3 dir_i = Vec3::UnitZ();  // as in the source
  Vec3 s_s = Vec3::UnitZ();    // C_SI dir_i
  double v_mag = 0.0;
};

class SkySource {
 public:
  virtual ~SkySource() = default;
  // Writes the brightest stars in the field, brightest first, at most out.size(); returns how
  // many were written.
  virtual int brightest_in_field(const Mat3& c_si, const PinholeCamera& camera, double mag_limit,
                                 std::span<FieldStar> out) const = 0;
  // Every star of the source, brightest first.
  virtual std::span<const SkyStar> stars() const = 0;
};

// A sky held as a star list sorted by brightness: a field query scans from the brightest star
// and stops at the first `out.size()` inside the field (about 1 400 tests for 10 stars V <= 9 in a
// 20 x 15 deg field).
class StarListSky final : public SkySource {
 public:
  explicit StarListSky(std::vector<SkyStar> stars);  // sorts by v_mag, stable
  int brightest_in_field(const Mat3& c_si, const PinholeCamera& camera, double mag_limit,
                         std::span<FieldStar> out) const override;
  std::span<const SkyStar> stars() const override { return stars_; }

 private:
  std::vector<SkyStar> stars_;
};

// Cumulative star counts N(V <= m) over the whole sky (Allen's Astrophysical Quantities),
// log-linearly interpolated; m in [-1.5, 10].
double cumulative_star_count(double v_mag);
// Its inverse: the magnitude at which the cumulative count reaches `count`.
double magnitude_at_count(double count);

// A synthetic sky: directions uniform on the sphere, magnitudes following cumulative_star_count
// down to mag_limit (about 117 000 stars at V <= 9). Deterministic in seed.
StarListSky make_synthetic_sky(double mag_limit, std::uint64_t seed);

}  // namespace dss::sim
