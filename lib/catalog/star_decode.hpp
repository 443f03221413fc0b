#pragma once
// Packed record -> CatalogEntry (SI-style units: radians, radians per Julian year).
#include "catalog/catalog.hpp"
#include "catalog/catalog_table.hpp"
#include "catalog/packed_star.hpp"

namespace dss::catalog::detail {

inline constexpr double kRadPerMas = kRadPerArcsec / 1000.0;

inline double ra_rad(const packed::Star& s) { return static_cast<double>(packed::ra_mas(s)) * kRadPerMas; }

inline double dec_rad(const packed::Star& s) {
  return static_cast<double>(static_cast<std::int64_t>(packed::dec_plus90_mas(s)) - packed::kDecOffsetMas) *
         kRadPerMas;
}

// Proper motion (0.1 mas/yr) and parallax (0.1 mas) of the star at table index `index`, from
// its record or, when escaped, from the exception table.
struct Motion01 {
  std::int32_t pmra, pmdec;
  std::uint32_t parallax;
};
Motion01 motion_of(std::uint32_t index);

inline void decode(std::uint32_t index, CatalogEntry& out) {
  const packed::Star& s = table::kStars[index];
  const Motion01 m = motion_of(index);
  out.id = packed::id(s);
  out.ra_rad = ra_rad(s);
  out.dec_rad = dec_rad(s);
  out.pmra_rad_per_yr = static_cast<double>(m.pmra) * (0.1 * kRadPerMas);
  out.pmdec_rad_per_yr = static_cast<double>(m.pmdec) * (0.1 * kRadPerMas);
  out.parallax_rad = static_cast<double>(m.parallax) * (0.1 * kRadPerMas);
  out.v_mag = static_cast<float>(packed::vmag_001(s)) / 100.0f;
}

}  // namespace dss::catalog::detail
