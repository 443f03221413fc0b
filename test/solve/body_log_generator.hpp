#pragma once
// Test-only generator of observation logs on Mars and the Moon by a chain independent of the
// project's forward model: the body's rotation (alpha0, delta0, W) and barycentric state come
// from astronomy-engine (test/data/bodies/astronomy_engine.json), star places from ERFA's
// primitives (eraPmpx for space motion and parallax from the observer's barycentric position,
// eraLdsun for the Sun's light deflection, eraAb for aberration with the observer's velocity
// = the body's + omega x r), the latitude conversions and the CO2 refraction (the formula of
// docs/bodies.md, inverted by Newton) written here. The project supplies only the frame
// conventions of docs/conventions.md (C_FN, the inclinometer angles), as for the Earth
// generator.
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "core/types.hpp"

namespace dss::test {

struct BodySite {
  std::string body;                 // "mars" or "moon"
  double a_m = 0.0, b_m = 0.0;      // the reference ellipsoid (a = b: a sphere)
  double lat_centric_rad = 0.0;     // planetocentric latitude of the observer itself
  double lon_rad = 0.0;             // east
  double h_m = 0.0;                 // above the ellipsoid
  double pressure_hpa = 0.0, temp_c = -60.0;  // Mars CO2 only
  Mat3 c_sa = Mat3::Identity();
};

// One fixture epoch (astronomy_engine.json: mars.epochs[k] or moon.epochs[k]).
struct BodyEpoch {
  std::string utc;  // "YYYY-MM-DDTHH:MM:SSZ", seconds 00
  double tdb_days = 0.0;
  double ra_deg[2] = {0, 0}, dec_deg[2] = {0, 0}, w_deg[2] = {0, 0};  // at t and t + 60 s
  Vec3 pos_au = Vec3::Zero(), vel_au_per_day = Vec3::Zero(), sun_pos_au = Vec3::Zero();
};
BodyEpoch body_epoch_from_fixture(const nlohmann::json& entry);

struct BodyFrame {
  double offset_s = 0.0;  // after the epoch, [0, 59]
  double heading_rad = 0.0, beta_rad = 0.0, gamma_rad = 0.0;
  int orientation = 0;
};

// One JSON log line with n_stars stars in the 20.2 x 15.2 deg field.
std::string generate_body_log_line(const BodySite& site, const BodyEpoch& epoch,
                                   const BodyFrame& frame, std::mt19937_64& rng, int n_stars = 10);
// The matching configuration ("body", "height_m", the atmosphere on Mars).
std::string generate_body_config(const BodySite& site);

// Planetographic latitude of a point at planetocentric latitude lat_c and height h (test-side).
double planetographic_of(const BodySite& site);

}  // namespace dss::test
