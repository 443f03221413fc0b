#include "host/simulated_log.hpp"

#include "host/observation_log.hpp"

namespace dss::host {

using nlohmann::ordered_json;

ordered_json calibration_json(const sim::SextantCalibration& c) {
  const InclinometerCalibration& i = c.incl;
  ordered_json j;
  j["r_x"] = {i.r_x_rad.x(), i.r_x_rad.y(), i.r_x_rad.z()};
  j["r_y"] = {i.r_y_rad.x(), i.r_y_rad.y(), i.r_y_rad.z()};
  j["dt_s"] = c.dt_s;
  j["dphi_rad"] = c.dphi_rad;
  j["S"] = {i.scale[0], i.scale[1]};
  j["K_S"] = {i.k_scale_per_c[0], i.k_scale_per_c[1]};
  j["K_Z"] = {i.k_zero_rad_per_c[0], i.k_zero_rad_per_c[1]};
  j["T_cal_c"] = i.t_cal_c;
  return j;
}

ordered_json truth_json(double lat_deg, double lon_deg, double h_m,
                        const sim::SextantCalibration& calibration) {
  ordered_json truth;
  truth["lat_deg"] = lat_deg;
  truth["lon_deg"] = lon_deg;
  truth["h_m"] = h_m;
  truth["calibration"] = calibration_json(calibration);
  return truth;
}

ordered_json simulated_frame_json(const sim::SimulatedFrame& f, bool ids_only) {
  ordered_json j;
  j["t"] = format_iso8601_utc(f.t_stamp);
  ordered_json stars = ordered_json::array();
  for (const sim::SimulatedStar& s : f.stars) {
    ordered_json r;
    r["id"] = s.id;
    r["v"] = {s.v_s.x(), s.v_s.y(), s.v_s.z()};
    if (!ids_only) {
      r["ra"] = s.ra_deg;
      r["dec"] = s.dec_deg;
      r["pmra"] = s.pmra_mas_per_yr;
      r["pmdec"] = s.pmdec_mas_per_yr;
      r["plx"] = s.plx_mas;
    }
    r["mag"] = s.mag;
    stars.push_back(std::move(r));
  }
  j["stars"] = std::move(stars);
  j["incl"] = {{"x_deg", f.incl.x_rad * kDegPerRad},
               {"y_deg", f.incl.y_rad * kDegPerRad},
               {"temp_c", f.incl.temp_c}};
  j["q_si"] = {f.q_si.w(), f.q_si.x(), f.q_si.y(), f.q_si.z()};
  j["orientation"] = f.orientation;
  return j;
}

}  // namespace dss::host
