#pragma once
// Packed record -> CatalogEntry (SI-style units: radians, radians per Julian year).
#include "catalog/catalog.hpp"
#include "catalog/packed_star.hpp"

namespace dss::catalog::detail {

inline constexpr double kRadPerMas = kRadPerArcsec / 1000.0;

inline double ra_rad(const packed::Star& s) { return static_cast<double>(packed::ra_mas(s)) * kRadPerMas; }

inline double dec_rad(const packed::Star& s) {
  return static_cast<double>(static_cast<std::int64_t>(packed::dec_plus90_mas(s)) - packed::kDecOffsetMas) *
         kRadPerMas;
}

inline void decode(const packed::Star& s, CatalogEntry& out) {
  out.id = packed::id(s);
  out.ra_rad = ra_rad(s);
  out.dec_rad = dec_rad(s);
  out.pmra_rad_per_yr = static_cast<double>(packed::pmra_01mas(s)) * (0.1 * kRadPerMas);
  out.pmdec_rad_per_yr = static_cast<double>(packed::pmdec_01mas(s)) * (0.1 * kRadPerMas);
  out.parallax_rad = static_cast<double>(packed::parallax_01mas(s)) * (0.1 * kRadPerMas);
  out.v_mag = static_cast<float>(packed::vmag_001(s)) / 100.0f;
}

}  // namespace dss::catalog::detail
