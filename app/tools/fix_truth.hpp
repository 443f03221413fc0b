#pragma once
// The true site of a run (a truth file of `dss simulate` or `dss hil --truth`: a JSON object with
// "lat_deg", "lon_deg" and optionally "h_m") and the error of a fix against it.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/geodesy.hpp"

namespace dss::tools {

struct Truth {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double h_m = 0.0;
};

// The truth file at `path`, or nullopt with `error` saying why not.
std::optional<Truth> read_truth_file(const std::string& path, std::string& error);

// The truth as the JSON object a truth file holds.
nlohmann::ordered_json truth_to_json(const Truth& truth);

// Adds "error_m" (great-circle distance to the truth, Gaussian mean radius of WGS84 at the truth)
// and "within_3_sigma" (error_m <= 3 sigma_geo_m) to a valid fix line; others are left alone.
void add_error_against_truth(nlohmann::ordered_json& fix, const Truth& truth);
// The same on another body's reference surface (its Gaussian mean radius at the truth).
void add_error_against_truth(nlohmann::ordered_json& fix, const Truth& truth, const Ellipsoid& surface);

}  // namespace dss::tools
