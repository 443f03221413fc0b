#pragma once
// The generated constant table one catalog library links (host: V <= 9, firmware: V <= the
// configured limit). Defined by the build-generated catalog_table_<variant>.cpp.
#include <cstdint>

#include "catalog/packed_star.hpp"

namespace dss::catalog::table {

extern const packed::Star kStars[];  // sorted by id (so by 1° band, then RA)
extern const std::uint32_t kCount;
// kBandStart[b] is the index of the first star of declination band b (Dec in [b-90°, b-89°)),
// kBandStart[kBands] == kCount.
extern const std::uint32_t kBandStart[packed::kBands + 1];
extern const float kMagLimit;
// The largest total proper motion in the table (mas/yr), to widen searches at other epochs.
extern const std::uint32_t kMaxProperMotionMasPerYr;

// Exact motion and parallax of the stars whose record carries packed::kMotionEscape, sorted by
// star index (kMotionExceptions[i].index indexes kStars).
struct MotionException {
  std::uint32_t index;
  std::int32_t pmra_01mas;
  std::int32_t pmdec_01mas;
  std::uint32_t parallax_01mas;
};
extern const MotionException kMotionExceptions[];
extern const std::uint32_t kMotionExceptionCount;

}  // namespace dss::catalog::table
