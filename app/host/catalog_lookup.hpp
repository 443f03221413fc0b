#pragma once
// The built-in catalog as the solve pipeline's star lookup (host): a record's id is looked up
// first; when it is absent or unknown and the frame carries q_si, the star is identified from
// the attitude (nearest catalog star within a tolerance, magnitude-checked, ambiguous matches
// rejected). Every outcome is counted once per star record.
#include <array>
#include <cstdint>
#include <map>
#include <optional>

#include "astro/apparent_place.hpp"
#include "catalog/catalog.hpp"
#include "host/solve_pipeline.hpp"

namespace dss::host {

struct CatalogLookupCounts {
  int by_id = 0;           // found by their id
  int id_unknown = 0;      // carried an id the catalog does not hold
  int no_attitude = 0;     // neither a known id nor q_si: cannot be identified
  std::array<int, catalog::kIdentifyStatusCount> by_attitude{};  // per IdentifyStatus
};

class CatalogLookup {
 public:
  // tolerance_rad: largest angle between the attitude-predicted direction and the catalog
  // star (the tracker's attitude error plus aberration and refraction, ~1').
  explicit CatalogLookup(double tolerance_rad);

  // Call before each solve: forgets the remembered records (their storage may be reused) and
  // sets the epoch for the proper motion of the candidates.
  void begin_solve(double years_since_j2000);

  // The pipeline's hook. Results are remembered per record, so the solve's second pass does
  // not count twice.
  StarLookup function();

  std::optional<astro::StarPlace> lookup(const StarLookupQuery& q);
  const CatalogLookupCounts& counts() const { return counts_; }

 private:
  double tolerance_rad_;
  catalog::IdentifyOptions identify_options_;
  std::map<const StarRecord*, std::optional<astro::StarPlace>> memo_;
  CatalogLookupCounts counts_;
};

astro::StarPlace star_place_from_catalog(const catalog::CatalogEntry& e);

}  // namespace dss::host
