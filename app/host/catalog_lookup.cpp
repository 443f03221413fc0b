#include "host/catalog_lookup.hpp"

#include <cmath>
#include <limits>

namespace dss::host {

astro::StarPlace star_place_from_catalog(const catalog::CatalogEntry& e) {
  return astro::StarPlace{e.ra_rad, e.dec_rad, e.pmra_rad_per_yr, e.pmdec_rad_per_yr,
                          e.parallax_rad};
}

CatalogLookup::CatalogLookup(double tolerance_rad) : tolerance_rad_(tolerance_rad) {}

void CatalogLookup::begin_solve(double years_since_j2000) {
  memo_.clear();
  identify_options_.years_since_j2000 = years_since_j2000;
}

StarLookup CatalogLookup::function() {
  return [this](const StarLookupQuery& q) { return lookup(q); };
}

std::optional<astro::StarPlace> CatalogLookup::lookup(const StarLookupQuery& q) {
  if (q.record == nullptr) return std::nullopt;
  if (const auto it = memo_.find(q.record); it != memo_.end()) return it->second;
  std::optional<astro::StarPlace> place;
  bool decided = false;
  if (q.record->id) {
    catalog::CatalogEntry e;
    if (catalog::find_by_id(*q.record->id, e)) {
      place = star_place_from_catalog(e);
      ++counts_.by_id;
      decided = true;
    } else {
      ++counts_.id_unknown;
    }
  }
  if (!decided) {
    if (q.s_inertial_approx) {
      const float mag = q.record->mag ? static_cast<float>(*q.record->mag)
                                      : std::numeric_limits<float>::quiet_NaN();
      const catalog::IdentifyResult r = catalog::identify_by_attitude(
          *q.s_inertial_approx, mag, tolerance_rad_, identify_options_);
      ++counts_.by_attitude[static_cast<std::size_t>(r.status)];
      if (r.status == catalog::IdentifyStatus::kMatched) place = star_place_from_catalog(r.entry);
    } else {
      ++counts_.no_attitude;
    }
  }
  memo_[q.record] = place;
  return place;
}

}  // namespace dss::host
