#include "host/fix_record.hpp"

namespace dss::host {

nlohmann::ordered_json to_json(const FixRecord& f) {
  nlohmann::ordered_json j;
  if (f.t) j["t"] = *f.t;
  if (!f.valid) {
    j["valid"] = false;
    j["error"] = f.error;
    if (!f.integrity.empty()) {
      j["integrity"] = f.integrity;
      j["n_excluded"] = f.n_excluded;
    }
    return j;
  }
  j["lat_deg"] = f.lat_deg;
  j["lon_deg"] = f.lon_deg;
  if (f.lat_planetographic_deg) j["lat_planetographic_deg"] = *f.lat_planetographic_deg;
  if (f.msd) j["msd"] = *f.msd;
  if (f.lmst_h) j["lmst_h"] = *f.lmst_h;
  if (f.heading_deg) j["heading_deg"] = *f.heading_deg;
  j["sigma_geo_m"] = f.sigma_geo_m;
  j["cov_north_east_m2"] = {{f.cov_north_east_m2[0][0], f.cov_north_east_m2[0][1]},
                            {f.cov_north_east_m2[1][0], f.cov_north_east_m2[1][1]}};
  j["n_stars"] = f.n_stars;
  j["n_frames"] = f.n_frames;
  j["rms_residual_arcsec"] = f.rms_residual_arcsec;
  j["n_excluded"] = f.n_excluded;
  if (f.protection_level_m) j["protection_level_m"] = *f.protection_level_m;
  else j["protection_level_m"] = nullptr;
  j["integrity"] = f.integrity.empty() ? "unavailable" : f.integrity;
  j["valid"] = true;
  return j;
}

// Replacing bytes that are not UTF-8 instead of throwing: a line is written whatever an error
// message quotes.
std::string to_json_line(const FixRecord& f) {
  return to_json(f).dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace dss::host
