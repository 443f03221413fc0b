#pragma once
// Test-only generator of observation logs by a path independent of the project's forward
// model: star places come from ERFA (eraAtoc13 for the field centre, eraAtco13 for every star,
// refraction included), Earth orientation for q_si from eraC2t06a. The project supplies only
// the frame conventions of DESIGN.md §3 (C_FN, the inclinometer angles).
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

// The matching configuration JSON.
std::string generate_config(const GeneratedSite& site);

}  // namespace dss::test
