#include "tools/fix_truth.hpp"

#include <cmath>
#include <fstream>

#include "core/geodesy.hpp"

namespace dss::tools {

std::optional<Truth> read_truth_file(const std::string& path, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "cannot read " + path;
    return std::nullopt;
  }
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    error = path + " is not a JSON object";
    return std::nullopt;
  }
  auto number = [&](const char* key, double& out) {
    const auto it = j.find(key);
    if (it == j.end()) return false;
    if (!it->is_number()) return false;
    out = it->get<double>();
    return std::isfinite(out);
  };
  Truth t;
  if (!number("lat_deg", t.lat_deg) || !number("lon_deg", t.lon_deg) || std::fabs(t.lat_deg) > 90.0 ||
      std::fabs(t.lon_deg) > 180.0) {
    error = path + ": \"lat_deg\" and \"lon_deg\" must be numbers within [-90, 90] and [-180, 180]";
    return std::nullopt;
  }
  if (j.contains("h_m") && !number("h_m", t.h_m)) {
    error = path + ": \"h_m\" must be a finite number";
    return std::nullopt;
  }
  return t;
}

nlohmann::ordered_json truth_to_json(const Truth& truth) {
  return {{"lat_deg", truth.lat_deg}, {"lon_deg", truth.lon_deg}, {"h_m", truth.h_m}};
}

void add_error_against_truth(nlohmann::ordered_json& fix, const Truth& truth) {
  add_error_against_truth(fix, truth, kWgs84);
}

void add_error_against_truth(nlohmann::ordered_json& fix, const Truth& truth, const Ellipsoid& surface) {
  if (fix.value("type", "") != "fix" || fix.value("valid", false) != true) return;
  const double lat_rad = truth.lat_deg * kRadPerDeg, lon_rad = truth.lon_deg * kRadPerDeg;
  const double e = great_circle_rad(fix["lat_deg"].get<double>() * kRadPerDeg,
                                    fix["lon_deg"].get<double>() * kRadPerDeg, lat_rad, lon_rad) *
                   mean_radius_m(surface, lat_rad);
  fix["error_m"] = e;
  fix["within_3_sigma"] = e <= 3.0 * fix["sigma_geo_m"].get<double>();
}

}  // namespace dss::tools
