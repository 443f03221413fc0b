#pragma once
// Test-only generator of observation logs by a path independent of the project's forward
// model: star places come from ERFA (eraAtoc13 for the field centre, eraAtco13 for every star,
// refraction included), Earth orientation for q_si from eraC2t06a. The project supplies only
// the frame conventions of docs/conventions.md (C_FN, the inclinometer angles).
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace dss::test {

struct GeneratedSite {
  double lat_rad = 0.0, lon_rad = 0.0, h_m = 0.0;
  double dut1_s = 0.0, xp_arcsec = 0.0, yp_arcsec = 0.0;
  double pressure_hpa = 0.0, temp_c = 10.0, rh = 0.0, wavelength_um = 0.55;
  Mat3 c_sa = Mat3::Identity();
};

struct GeneratedFrame {
  int year, month, day, hour, minute;
  double second;  // may be >= 60 inside a leap second
  double heading_rad = 0.0, beta_rad = 0.0, gamma_rad = 0.0;
  int orientation = 0;
  double dut1_step_s = 0.0;  // added to the site's dut1 (+1 after a leap second)
};

// One JSON line per frame (10 stars inside a 20.2 x 15.2 deg field, with ra/dec/pm/plx).
std::string generate_log_line(const GeneratedSite& site, const GeneratedFrame& frame,
                              std::mt19937_64& rng, int n_stars = 10);

// A catalogue star offered to the generator (ICRS J2000, deg, mas/yr, mas).
struct CandidateStar {
  std::uint32_t id;
  double ra_deg, dec_deg, pmra_mas_per_yr, pmdec_mas_per_yr, plx_mas;
  double mag;
};
struct CandidateOptions {
  bool write_radec = true;  // false: the record carries neither ra/dec nor motions
  bool write_id = true;     // false: no id either (identification by attitude only)
  int max_stars = 10;       // the brightest in the field
};
// One JSON line from the candidates that fall in the field (brightest first).
std::string generate_log_line_from(const GeneratedSite& site, const GeneratedFrame& frame,
                                   const std::vector<CandidateStar>& candidates,
                                   const CandidateOptions& options);
// ICRS direction (deg) of the frame's boresight, for choosing candidates.
void boresight_radec_deg(const GeneratedSite& site, const GeneratedFrame& frame, double& ra_deg,
                         double& dec_deg);

// The matching configuration JSON.
std::string generate_config(const GeneratedSite& site);

}  // namespace dss::test
