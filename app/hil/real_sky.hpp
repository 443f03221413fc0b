#pragma once
// The real sky as a star tracker sees it, for emulators and tests: every star of the linked
// catalog (dss_catalog_host or dss_catalog_firmware, chosen by the consumer's link) up to a
// magnitude limit, its apparent place at the epoch for the observer (ApparentPlace: space
// motion, parallax, light deflection, annual and diurnal aberration, C_FI), refraction added for
// the atmosphere, inside the tracker's field, the brightest first, with white noise on the
// measured unit vectors. Host only (heap allowed).
#include <cstdint>
#include <random>
#include <vector>

#include "astro/body.hpp"
#include "astro/earth_orientation.hpp"
#include "astro/refraction.hpp"
#include "core/defaults.hpp"
#include "core/types.hpp"

namespace dss::hil {

struct RealSkyConfig {
  double mag_limit = 6.5;          // the firmware catalog's limit: the tracker reports ids it knows
  double half_fov_x_rad = 10.1 * kRadPerDeg;  // the paper's 2592 x 1944 px, 2.2 um, 16 mm
  double half_fov_y_rad = 7.6 * kRadPerDeg;
  int max_stars = 10;
  double sigma_star_rad = defaults::kSigmaStarArcsec * kRadPerArcsec;
  astro::EarthOrientationParams eop{};
  astro::Atmosphere atmosphere{};  // on Mars its model is the CO2 one whatever it says
  astro::BodyId body = astro::BodyId::kEarth;  // the body the site is on (docs/bodies.md)
};

struct SeenStar {
  std::uint32_t id = 0;
  Vec3 v_s = Vec3::UnitZ();     // measured apparent unit vector in F_S (noise included)
  Vec3 v_s_true = Vec3::UnitZ();  // without noise
  double mag = 0.0;
};

// The stars seen at t_utc_us by a tracker of attitude c_fs (F_S -> F_F, the body-fixed frame) at
// the site: lat_rad is the latitude of the surface normal (geodetic, planetographic on Mars).
// Returns an empty list when the epoch cannot be reduced.
std::vector<SeenStar> observe_real_sky(const RealSkyConfig& cfg, std::int64_t t_utc_us,
                                       double lat_rad, double lon_rad, double h_m, const Mat3& c_fs,
                                       std::mt19937_64& rng);

// The catalog star of V <= mag_limit nearest to star `id` (itself excluded) within max_sep_rad:
// what a tracker that misidentifies `id` reports in its place. Returns its id, or 0 when `id` is
// not in the catalog or no star is that close.
std::uint32_t nearest_other_star(std::uint32_t id, double mag_limit, double max_sep_rad);
// A neighbour farther than this is not a plausible confusion.
inline constexpr double kMaxNeighbourRad = 5.0 * kRadPerDeg;

}  // namespace dss::hil
