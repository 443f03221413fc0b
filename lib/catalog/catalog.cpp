// Lookup in the generated table: decoding of the packed records and binary search by id.
#include "catalog/catalog.hpp"

#include "catalog/catalog_table.hpp"
#include "catalog/star_decode.hpp"

namespace dss::catalog {

std::size_t size() { return table::kCount; }

float magnitude_limit() { return table::kMagLimit; }

std::size_t table_bytes() {
  return static_cast<std::size_t>(table::kCount) * sizeof(packed::Star) + sizeof(table::kBandStart) +
         static_cast<std::size_t>(table::kMotionExceptionCount) * sizeof(table::MotionException);
}

namespace detail {

Motion01 motion_of(std::uint32_t index) {
  const packed::Star& s = table::kStars[index];
  if (!packed::motion_escaped(s)) {
    return Motion01{packed::pmra_01mas(s), packed::pmdec_01mas(s), packed::parallax_01mas(s)};
  }
  std::uint32_t lo = 0;
  std::uint32_t hi = table::kMotionExceptionCount;
  while (lo < hi) {
    const std::uint32_t mid = lo + (hi - lo) / 2U;
    if (table::kMotionExceptions[mid].index < index) {
      lo = mid + 1U;
    } else {
      hi = mid;
    }
  }
  // The generator writes an exception for every escaped record, so lo is its entry.
  const table::MotionException& e = table::kMotionExceptions[lo];
  return Motion01{e.pmra_01mas, e.pmdec_01mas, e.parallax_01mas};
}

}  // namespace detail

bool find_by_id(std::uint32_t id, CatalogEntry& out) {
  const IdCell cell = decode_id(id);
  if (cell.zone >= kIdZones || cell.ra_cell >= kIdRaCells) return false;
  // Ids sort by band first, so only the star's own band is searched.
  const std::uint32_t band = cell.zone / packed::kCellsPerBand;
  std::uint32_t lo = table::kBandStart[band];
  std::uint32_t hi = table::kBandStart[band + 1];
  while (lo < hi) {
    const std::uint32_t mid = lo + (hi - lo) / 2U;
    if (packed::id(table::kStars[mid]) < id) {
      lo = mid + 1U;
    } else {
      hi = mid;
    }
  }
  if (lo == table::kBandStart[band + 1] || packed::id(table::kStars[lo]) != id) return false;
  detail::decode(lo, out);
  return true;
}

bool entry_at(std::size_t index, CatalogEntry& out) {
  if (index >= table::kCount) return false;
  detail::decode(static_cast<std::uint32_t>(index), out);
  return true;
}

}  // namespace dss::catalog
