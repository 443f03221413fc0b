#include "gravity/deflection_grid.hpp"

#include <cmath>
#include <vector>

namespace dss::gravity {

namespace {

// One row: through the field's circle engine where there is one, else point by point.
void grid_row(const DeflectionModel& model, double lat_deg, const std::vector<double>& lons_deg,
              std::vector<GridPoint>& out) {
  out.clear();
  const FieldDeflection* field = model.field();
  if (!field) {
    for (double lon : lons_deg) {
      const DeflectionEstimate e = model.at(lat_deg * kRadPerDeg, lon * kRadPerDeg, 0.0, std::nullopt);
      out.push_back({lat_deg, lon, e.xi_arcsec, e.eta_arcsec, e.undulation_m});
    }
    return;
  }
  const astro::Body& b = model.body();
  const double lat_g = b.planetocentric_latitude
                           ? astro::planetographic_from_planetocentric_rad(b.surface, lat_deg * kRadPerDeg, 0.0)
                           : lat_deg * kRadPerDeg;
  std::vector<double> lons_rad;
  for (double lon : lons_deg) lons_rad.push_back(lon * kRadPerDeg);
  const GridRow row = field->row(lat_g, lons_rad);
  for (std::size_t k = 0; k < lons_rad.size(); ++k)
    out.push_back({lat_deg, lons_deg[k], row.deflection[k].xi_rad * kArcsecPerRad,
                   row.deflection[k].eta_rad * kArcsecPerRad, row.undulation_m[k]});
}

}  // namespace

GridStatistics deflection_grid(const DeflectionModel& model, double step_deg,
                               const std::function<void(const GridPoint&)>& each) {
  const int rows = static_cast<int>(std::lround(180.0 / step_deg));
  const int cols = static_cast<int>(std::lround(360.0 / step_deg));
  std::vector<double> lons;
  for (int j = 0; j < cols; ++j) lons.push_back(-180.0 + (j + 0.5) * 360.0 / cols);
  double sum_w = 0, sum_d2 = 0, sum_xi2 = 0, sum_eta2 = 0, sum_n2 = 0;
  GridStatistics s;
  std::vector<GridPoint> row;
  for (int i = 0; i < rows; ++i) {
    const double lat = -90.0 + (i + 0.5) * 180.0 / rows;
    const double w = std::cos(lat * kRadPerDeg);
    grid_row(model, lat, lons, row);
    for (const GridPoint& p : row) {
      if (each) each(p);
      sum_w += w;
      sum_xi2 += w * p.xi_arcsec * p.xi_arcsec;
      sum_eta2 += w * p.eta_arcsec * p.eta_arcsec;
      sum_d2 += w * (p.xi_arcsec * p.xi_arcsec + p.eta_arcsec * p.eta_arcsec);
      sum_n2 += w * p.undulation_m * p.undulation_m;
      s.max_deflection_arcsec = std::fmax(s.max_deflection_arcsec, std::hypot(p.xi_arcsec, p.eta_arcsec));
      ++s.points;
    }
  }
  s.rms_deflection_arcsec = std::sqrt(sum_d2 / sum_w);
  s.rms_xi_arcsec = std::sqrt(sum_xi2 / sum_w);
  s.rms_eta_arcsec = std::sqrt(sum_eta2 / sum_w);
  s.rms_undulation_m = std::sqrt(sum_n2 / sum_w);
  return s;
}

}  // namespace dss::gravity
