#pragma once
// A global grid of a body's deflection of the vertical at cell centres (for maps and the
// published global figures, docs/gravity.md) and its area-weighted statistics. Rows are in
// the body's own latitude (planetocentric on Mars); the static field only (no lunar tide).
#include <functional>

#include "gravity/deflection_model.hpp"

namespace dss::gravity {

struct GridPoint {
  double lat_deg = 0.0, lon_deg = 0.0;
  double xi_arcsec = 0.0, eta_arcsec = 0.0, undulation_m = 0.0;
};

struct GridStatistics {
  long points = 0;
  double rms_deflection_arcsec = 0.0;  // of sqrt(xi^2 + eta^2), weighted by cos(lat)
  double rms_xi_arcsec = 0.0, rms_eta_arcsec = 0.0;
  double max_deflection_arcsec = 0.0;
  double rms_undulation_m = 0.0;
};

// Every cell centre of a step_deg grid, south row first, each row west to east from -180 deg;
// `each` (may be empty) sees every point.
GridStatistics deflection_grid(const DeflectionModel& model, double step_deg,
                               const std::function<void(const GridPoint&)>& each);

}  // namespace dss::gravity
