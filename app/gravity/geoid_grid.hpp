#pragma once
// A geoid-height grid in the NOAA VDatum .gtx form (Debian's proj-data ships EGM96 on 15' as
// /usr/share/proj/egm96_15.gtx): a big-endian header (south-west latitude and longitude, step in
// latitude and longitude, degrees; rows, columns) and float32 heights (m), south row first.
// The deflection of the vertical is the geoid's slope (Heiskanen & Moritz 2-8):
// xi = -dN / (M dphi), eta = -dN / (N_pv cos phi dlambda), by fourth-order central differences at the nodes,
// interpolated bilinearly like the height.
#include <string>
#include <vector>

#include "core/geodesy.hpp"

namespace dss::gravity {

struct GeoidSample {
  double height_m = 0.0;
  double xi_rad = 0.0;
  double eta_rad = 0.0;
};

class GeoidGrid {
 public:
  // False with `error` on a file that is not a whole .gtx grid.
  bool load(const std::string& path, std::string& error);
  // At geodetic lat, lon on `surface` (the ellipsoid the geoid heights refer to).
  GeoidSample at(double lat_rad, double lon_rad, const Ellipsoid& surface) const;
  double step_rad() const { return dlat_deg_ * kRadPerDeg; }

 private:
  double node(int row, int col) const;  // col wraps around the globe, row clamps at the poles
  GeoidSample node_sample(int row, int col, const Ellipsoid& surface) const;
  double lat0_deg_ = 0.0, lon0_deg_ = 0.0, dlat_deg_ = 0.0, dlon_deg_ = 0.0;
  int rows_ = 0, cols_ = 0;
  std::vector<float> heights_m_;
};

}  // namespace dss::gravity
