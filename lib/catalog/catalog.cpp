// Lookup in the generated table: decoding of the packed records and binary search by id.
#include "catalog/catalog.hpp"

#include "catalog/catalog_table.hpp"
#include "catalog/star_decode.hpp"

namespace dss::catalog {

std::size_t size() { return table::kCount; }

float magnitude_limit() { return table::kMagLimit; }

std::size_t table_bytes() {
  return static_cast<std::size_t>(table::kCount) * sizeof(packed::Star) + sizeof(table::kBandStart);
}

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
  detail::decode(table::kStars[lo], out);
  return true;
}

bool entry_at(std::size_t index, CatalogEntry& out) {
  if (index >= table::kCount) return false;
  detail::decode(table::kStars[index], out);
  return true;
}

}  // namespace dss::catalog
