#pragma once
// The built-in star catalog (ICRS, epoch and equinox J2000.0, proper motion, parallax, V) and
// identification of a star from an approximate inertial direction (the tracker's attitude).
//
// The table is generated at build time from KStars' `stars.dat` (Hipparcos / Tycho, V <= 8.99)
// and linked as constant data: `dss_catalog_host` holds every star (V <= 9), and
// `dss_catalog_firmware` the stars with V <= DSS_FIRMWARE_CATALOG_VMAX (default 6.5). Both
// define the functions below; link exactly one of them. Nothing here allocates or throws, and
// every function is reentrant (decoded entries are written to caller storage).
//
// Ids. The source file carries no catalog numbers, so ids are positional and stable: they
// depend only on the star's J2000 position in the source (and, for stars sharing a 0.01° cell,
// on their magnitude rank), so the host and firmware tables give a star the same id. With
// integer milliarcseconds a = RA in [0, 1 296 000 000) and d = Dec + 90° in [0, 648 000 000]:
//   Z = d / 36000 (0.01° zone, 0..18000, 18000 folded into 17999), R = a / 36000 (0.01° of RA),
//   id = ((((Z / 100) * 36000 + R) * 100 + Z % 100) * 4 + k),
// k = 0..3 numbering the stars of one cell from the brightest. So ids sort by 1° declination
// band, then by RA, which makes the id-sorted table its own spatial index; `decode_id` inverts it.
#include <cstddef>
#include <cstdint>
#include <limits>

#include "core/types.hpp"

namespace dss::catalog {

struct CatalogEntry {
  std::uint32_t id;
  double ra_rad, dec_rad;      // ICRS, J2000.0
  double pmra_rad_per_yr;      // mu_alpha * cos(delta)
  double pmdec_rad_per_yr;
  double parallax_rad;
  float v_mag;
};

// Number of stars in the linked table, its V limit, and its constant-data size in bytes.
std::size_t size();
float magnitude_limit();
std::size_t table_bytes();

// O(log n) lookup by id. Returns false (out untouched) when the id is not in the linked table.
bool find_by_id(std::uint32_t id, CatalogEntry& out);

// The i-th star in id order (0 <= i < size()). Returns false (out untouched) when out of range.
bool entry_at(std::size_t index, CatalogEntry& out);

// Statuses are small consecutive integers so callers can keep one counter per status.
enum class IdentifyStatus : std::uint8_t {
  kMatched = 0,         // exactly one acceptable star; entry is it
  kNoMatch,             // no catalog star within the tolerance
  kAmbiguous,           // a second acceptable star within the tolerance or the distance ratio
  kMagnitudeMismatch,   // stars within the tolerance, but none of compatible magnitude
  kInvalidInput,        // zero / non-finite direction, non-positive or non-finite tolerance
};
inline constexpr int kIdentifyStatusCount = 5;

constexpr const char* to_string(IdentifyStatus s) {
  switch (s) {
    case IdentifyStatus::kMatched: return "matched";
    case IdentifyStatus::kNoMatch: return "no match";
    case IdentifyStatus::kAmbiguous: return "ambiguous";
    case IdentifyStatus::kMagnitudeMismatch: return "magnitude mismatch";
    case IdentifyStatus::kInvalidInput: return "invalid input";
  }
  return "unknown";
}

struct IdentifyOptions {
  // |v_mag - mag| allowed when a magnitude is given (trackers' instrumental magnitudes differ
  // from V by a colour term).
  float mag_tolerance = 1.0f;
  // Ambiguous also when the second-nearest acceptable star is closer than this multiple of the
  // nearest one's distance (even just outside the tolerance). <= 1 disables the ratio test.
  double min_distance_ratio = 2.0;
  // Catalog positions are J2000; at tolerances of arcminutes the proper motion over decades is
  // negligible for all but a few hundred stars. A non-zero value moves candidates linearly by
  // their proper motion over this many Julian years before measuring distances.
  double years_since_j2000 = 0.0;
};

struct IdentifyResult {
  IdentifyStatus status = IdentifyStatus::kNoMatch;
  CatalogEntry entry{};                 // the match (kMatched) or the nearest acceptable star
  double separation_rad = std::numeric_limits<double>::quiet_NaN();       // distance to entry
  double next_separation_rad = std::numeric_limits<double>::quiet_NaN();  // runner-up, if any
};

// Nearest catalog star to the (not necessarily unit) inertial direction, within tolerance_rad,
// with |v_mag - mag| <= mag_tolerance unless mag_or_nan is NaN. Ambiguous matches are rejected.
IdentifyResult identify_by_attitude(const Vec3& s_inertial_approx, float mag_or_nan,
                                    double tolerance_rad);
IdentifyResult identify_by_attitude(const Vec3& s_inertial_approx, float mag_or_nan,
                                    double tolerance_rad, const IdentifyOptions& options);

// The id scheme (see the top of this file), shared by the generator's documentation and tests.
struct IdCell {
  std::uint32_t zone;      // Z: 0.01° declination zone, Dec in [Z/100 - 90°, (Z+1)/100 - 90°)
  std::uint32_t ra_cell;   // R: 0.01° of RA, RA in [R/100°, (R+1)/100°)
  std::uint32_t rank;      // k: 0..3 within the cell, brightest first
};
inline constexpr std::uint32_t kIdZones = 18000;
inline constexpr std::uint32_t kIdRaCells = 36000;

constexpr std::uint32_t make_id(std::uint32_t zone, std::uint32_t ra_cell, std::uint32_t rank) {
  return ((((zone / 100U) * kIdRaCells + ra_cell) * 100U + zone % 100U) * 4U) + rank;
}

constexpr IdCell decode_id(std::uint32_t id) {
  const std::uint32_t rank = id % 4U;
  std::uint32_t q = id / 4U;
  const std::uint32_t zone_fine = q % 100U;
  q /= 100U;
  const std::uint32_t ra_cell = q % kIdRaCells;
  const std::uint32_t band = q / kIdRaCells;
  return IdCell{band * 100U + zone_fine, ra_cell, rank};
}

}  // namespace dss::catalog
