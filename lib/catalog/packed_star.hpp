#pragma once
// The packed star record of the generated tables: 96 bits (three 32-bit words, 12 bytes a star),
// fields at fixed bit offsets, least significant bit first across w[0], w[1], w[2]:
//   bits  0-23  RA in 0.01 s of time (= 150 mas), [0, 8 640 000)   the source's own unit
//   bits 24-46  Dec + 90° in 0.1″ (= 100 mas), [0, 6 480 000]      the source's own unit
//   bits 47-48  rank within the star's 0.01° cell (the id's k)
//   bits 49-59  V + 5.00 in 0.01 mag, unsigned (-5.00 .. 15.47)
//   bits 60-72  mu_alpha cos(delta), 0.1 mas/yr, two's complement (±409.5 mas/yr)
//   bits 73-85  mu_delta, 0.1 mas/yr, two's complement
//   bits 86-95  parallax, 0.1 mas, unsigned (0 .. 102.3 mas)
// The source (KStars' stars.dat) gives RA to 0.01 s and Dec to 0.1″, so these units lose
// nothing. The few stars whose motion or parallax does not fit (180 of the 8 874 with V <= 6.5,
// e.g. Sirius, Arcturus, Groombridge 1830) carry kMotionEscape in the mu_alpha field and their
// exact values in the table's motion exceptions (catalog_table.hpp). The id (catalog.hpp) is a
// function of the position and rank alone, so it is not stored. The generator
// (scripts/catalog/generate_catalog.py) writes exactly this layout and refuses values out of range.
#include <cstdint>

#include "catalog/catalog.hpp"

namespace dss::catalog::packed {

inline constexpr std::uint32_t kMasPerRaUnit = 150U;   // 0.01 s of time
inline constexpr std::uint32_t kMasPerDecUnit = 100U;  // 0.1″
inline constexpr std::int64_t kDecOffsetMas = 324000000;  // 90° in mas
inline constexpr std::uint32_t kMasPerCell = 36000U;      // 0.01°
inline constexpr int kBands = 180;                         // 1° declination bands
inline constexpr std::uint32_t kCellsPerBand = 100U;       // 0.01° zones per band

struct Field {
  unsigned offset;
  unsigned width;
};
inline constexpr Field kRa{0, 24};
inline constexpr Field kDec{24, 23};
inline constexpr Field kRank{47, 2};
inline constexpr Field kVmag{49, 11};
inline constexpr Field kPmra{60, 13};
inline constexpr Field kPmdec{73, 13};
inline constexpr Field kParallax{86, 10};
// mu_alpha field value of a star whose motion and parallax are in the exception table.
inline constexpr std::int32_t kMotionEscape = -(1 << (kPmra.width - 1));

struct Star {
  std::uint32_t w[3];
};

// A field never spans more than two words, so one 64-bit window holds it. The field is a
// template argument so each accessor compiles to a shift and a mask (the search's inner loop).
template <Field F>
constexpr std::uint32_t get(const Star& s) {
  constexpr unsigned kWord = F.offset / 32U;
  constexpr unsigned kShift = F.offset % 32U;
  constexpr std::uint32_t kMask = static_cast<std::uint32_t>((std::uint64_t{1} << F.width) - 1U);
  if constexpr (kShift + F.width <= 32U) {
    return (s.w[kWord] >> kShift) & kMask;
  } else {
    const std::uint64_t window = s.w[kWord] | (static_cast<std::uint64_t>(s.w[kWord + 1U]) << 32);
    return static_cast<std::uint32_t>(window >> kShift) & kMask;
  }
}

template <Field F>
constexpr std::int32_t get_signed(const Star& s) {
  const std::int32_t x = static_cast<std::int32_t>(get<F>(s));
  constexpr std::int32_t kHalf = std::int32_t{1} << (F.width - 1U);
  return x >= kHalf ? x - 2 * kHalf : x;
}

constexpr std::uint32_t ra_mas(const Star& s) { return get<kRa>(s) * kMasPerRaUnit; }
constexpr std::uint32_t dec_plus90_mas(const Star& s) { return get<kDec>(s) * kMasPerDecUnit; }
constexpr std::uint32_t rank(const Star& s) { return get<kRank>(s); }
constexpr std::int32_t vmag_001(const Star& s) { return static_cast<std::int32_t>(get<kVmag>(s)) - 500; }
constexpr bool motion_escaped(const Star& s) { return get_signed<kPmra>(s) == kMotionEscape; }
// The in-record motion; meaningful only when !motion_escaped(s) (see catalog_table.hpp).
constexpr std::int32_t pmra_01mas(const Star& s) { return get_signed<kPmra>(s); }
constexpr std::int32_t pmdec_01mas(const Star& s) { return get_signed<kPmdec>(s); }
constexpr std::uint32_t parallax_01mas(const Star& s) { return get<kParallax>(s); }

constexpr std::uint32_t zone(const Star& s) {
  const std::uint32_t z = get<kDec>(s) / (kMasPerCell / kMasPerDecUnit);
  return z < kIdZones ? z : kIdZones - 1U;  // Dec = +90° exactly folds into the last zone
}
constexpr std::uint32_t ra_cell(const Star& s) { return get<kRa>(s) / (kMasPerCell / kMasPerRaUnit); }
constexpr std::uint32_t band(const Star& s) { return zone(s) / kCellsPerBand; }
constexpr std::uint32_t id(const Star& s) { return make_id(zone(s), ra_cell(s), rank(s)); }

}  // namespace dss::catalog::packed
