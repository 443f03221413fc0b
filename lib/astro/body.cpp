#include "astro/body.hpp"

#include <cmath>

#include "core/rotations.hpp"

namespace dss::astro {

const Body& body(BodyId id) {
  switch (id) {
    case BodyId::kMars: return kMarsBody;
    case BodyId::kMoon: return kMoonBody;
    case BodyId::kEarth: break;
  }
  return kEarthBody;
}

bool body_id_valid(std::uint8_t raw) { return raw < kBodyCount; }

bool body_from_name(std::string_view name, BodyId& id) {
  for (int k = 0; k < kBodyCount; ++k) {
    const Body& b = body(static_cast<BodyId>(k));
    if (name == b.name) {
      id = b.id;
      return true;
    }
  }
  return false;
}

Mat3 pole_node_matrix(const PoleAngles& p) {
  return rot1(0.5 * kPi - p.dec_rad) * rot3(0.5 * kPi + p.ra_rad);
}

Mat3 c_fi_from_pole(const PoleAngles& p) { return rot3(p.w_rad) * pole_node_matrix(p); }

Status utc_to_tdb(const UtcTime& utc, JulianDate& tdb, const LeapSecondTable& table) {
  JulianDate tt;
  const Status st = utc_to_tt(utc, tt, table);
  if (st != Status::kOk) return st;
  tdb = tt.plus_seconds(tdb_minus_tt_s(tt));
  return Status::kOk;
}

double planetocentric_from_planetographic_rad(const Ellipsoid& e, double lat_graphic_rad,
                                              double h_m) {
  const Vec3 r = position_f_from_geodetic(e, lat_graphic_rad, 0.0, h_m);
  return std::atan2(r.z(), r.x());
}

double planetographic_from_planetocentric_rad(const Ellipsoid& e, double lat_centric_rad,
                                              double h_m) {
  if (e.f == 0.0 || std::fabs(lat_centric_rad) >= 0.5 * kPi) return lat_centric_rad;
  // On the surface the relation is exact (tan = tan / (1 - e^2)); the height's share then
  // converges by fixed point (the derivative of the map is within e^2 of one).
  double lat = std::atan(std::tan(lat_centric_rad) / (1.0 - e.e2()));
  for (int k = 0; k < 6; ++k)
    lat += lat_centric_rad - planetocentric_from_planetographic_rad(e, lat, h_m);
  return lat;
}

}  // namespace dss::astro
