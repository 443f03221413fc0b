#pragma once
// One fix as the host tools write it (docs/file-formats.md, "Fix output"): JSON Lines, one object a line.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace dss::host {

struct FixRecord {
  std::optional<std::string> t;  // ISO 8601 UTC with Z; absent when unknown
  bool valid = false;
  std::string error;             // set when !valid
  double lat_deg = 0.0;  // geodetic; planetocentric on Mars and the Moon (docs/bodies.md)
  double lon_deg = 0.0;
  // Mars only: the ellipsoid-normal latitude, the Mars Sol Date and the local mean solar time.
  std::optional<double> lat_planetographic_deg;
  std::optional<double> msd;
  std::optional<double> lmst_h;
  std::optional<double> heading_deg;
  double sigma_geo_m = 0.0;
  double cov_north_east_m2[2][2] = {{0, 0}, {0, 0}};
  int n_stars = 0;
  int n_frames = 0;
  double rms_residual_arcsec = 0.0;
  // Integrity (docs/integrity.md): "ok", "excluded", "unavailable" or the reason it failed;
  // empty when the fix never reached the test (then not written).
  std::string integrity;
  int n_excluded = 0;
  std::optional<double> protection_level_m;  // absent when integrity is unavailable
};

nlohmann::ordered_json to_json(const FixRecord& fix);

// One line of JSON, no trailing newline.
std::string to_json_line(const FixRecord& fix);

}  // namespace dss::host
