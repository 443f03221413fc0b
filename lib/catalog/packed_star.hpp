#pragma once
// The packed star record of the generated tables: four 32-bit words, 16 bytes a star.
//   w0 bits 0-30  RA in mas, [0, 1 296 000 000)          bit 31  rank bit 0
//   w1 bits 0-29  Dec + 90° in mas, [0, 648 000 000]      bit 30  rank bit 1, bit 31 zero
//   w2 bits 0-17  mu_alpha cos(delta), 0.1 mas/yr, two's complement (±13 107.1 mas/yr)
//      bits 18-31 parallax, 0.1 mas, unsigned (0 .. 1 638.3 mas)
//   w3 bits 0-17  mu_delta, 0.1 mas/yr, two's complement
//      bits 18-31 V + 5.00 in 0.01 mag, unsigned (-5.00 .. 158.83)
// The id (catalog.hpp) is a function of w0 and w1 alone, so it is not stored. The generator
// (scripts/catalog/generate_catalog.py) writes exactly this layout and refuses values out of range.
#include <cstdint>

#include "catalog/catalog.hpp"

namespace dss::catalog::packed {

inline constexpr std::uint32_t kRaMasMask = 0x7FFFFFFFU;
inline constexpr std::uint32_t kDecMasMask = 0x3FFFFFFFU;
inline constexpr std::int64_t kDecOffsetMas = 324000000;  // 90° in mas
inline constexpr std::uint32_t kMasPerCell = 36000U;      // 0.01°
inline constexpr int kBands = 180;                         // 1° declination bands
inline constexpr std::uint32_t kCellsPerBand = 100U;       // 0.01° zones per band

struct Star {
  std::uint32_t w[4];
};

constexpr std::uint32_t ra_mas(const Star& s) { return s.w[0] & kRaMasMask; }
constexpr std::uint32_t dec_plus90_mas(const Star& s) { return s.w[1] & kDecMasMask; }
constexpr std::uint32_t rank(const Star& s) { return (s.w[0] >> 31) | (((s.w[1] >> 30) & 1U) << 1); }

constexpr std::int32_t signed18(std::uint32_t v) {
  const std::int32_t x = static_cast<std::int32_t>(v & 0x3FFFFU);
  return (x & 0x20000) != 0 ? x - 0x40000 : x;
}
constexpr std::int32_t pmra_01mas(const Star& s) { return signed18(s.w[2]); }
constexpr std::int32_t pmdec_01mas(const Star& s) { return signed18(s.w[3]); }
constexpr std::uint32_t parallax_01mas(const Star& s) { return s.w[2] >> 18; }
constexpr std::int32_t vmag_001(const Star& s) { return static_cast<std::int32_t>(s.w[3] >> 18) - 500; }

constexpr std::uint32_t zone_of_dec_plus90_mas(std::uint32_t d) {
  const std::uint32_t z = d / kMasPerCell;
  return z < kIdZones ? z : kIdZones - 1U;  // Dec = +90° exactly folds into the last zone
}
constexpr std::uint32_t zone(const Star& s) { return zone_of_dec_plus90_mas(dec_plus90_mas(s)); }
constexpr std::uint32_t ra_cell(const Star& s) { return ra_mas(s) / kMasPerCell; }
constexpr std::uint32_t band(const Star& s) { return zone(s) / kCellsPerBand; }
constexpr std::uint32_t id(const Star& s) { return make_id(zone(s), ra_cell(s), rank(s)); }

}  // namespace dss::catalog::packed
