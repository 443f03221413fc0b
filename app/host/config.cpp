#include "host/config.hpp"

#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "host/calibration_settings.hpp"
#include "host/json_fields.hpp"

namespace dss::host {

namespace {

using nlohmann::json;
namespace jf = json_fields;

// "integrity" and noise.sigma_floor_arcsec: the firmware's field list (protocol/settings.hpp)
// walked with the file's names, each value range-checked as SET_INTEGRITY would.
class IntegrityFields {
 public:
  IntegrityFields(const json* integrity, const json* noise, std::string& err)
      : integrity_(integrity), noise_(noise), err_(err) {}
  void f64(double& x, double lo, double hi) { take(x, lo, hi, false); }
  void u8(std::uint8_t& x, std::uint8_t lo, std::uint8_t hi) {
    double v = x;
    if (take(v, lo, hi, true)) x = static_cast<std::uint8_t>(v);
  }
  void u32(std::uint32_t&, std::uint32_t, std::uint32_t) { ++index_; }
  bool ok() const { return ok_; }

 private:
  bool take(double& x, double lo, double hi, bool integer) {
    static constexpr const char* kNames[] = {"p_false_alarm", "integrity_risk", "p_fault_per_star",
                                             "max_excluded", "sigma_floor_arcsec", "incl_temp_min_c",
                                             "incl_temp_max_c", "incl_frozen_frames"};
    const int i = index_++;
    const bool in_noise = i == 4;
    const json* obj = in_noise ? noise_ : integrity_;
    const std::string path = in_noise ? "noise." : "integrity.";
    if (!ok_ || !obj || i >= 8) return false;
    std::optional<double> v;
    if (!jf::number(*obj, kNames[i], path, v, err_)) return ok_ = false;
    if (!v) return false;
    if (!(*v >= lo && *v <= hi) || (integer && *v != std::floor(*v))) {
      err_ = path + kNames[i] + " = " + std::to_string(*v) + " is outside [" + std::to_string(lo) +
             ", " + std::to_string(hi) + "]" + (integer ? " or not an integer" : "");
      return ok_ = false;
    }
    x = *v;
    return true;
  }
  const json* integrity_;
  const json* noise_;
  std::string& err_;
  int index_ = 0;
  bool ok_ = true;
};

bool parse_integrity(const json& root, Config& c, std::string& err) {
  const json* integrity = nullptr;
  const json* noise = nullptr;
  if (!jf::object(root, "integrity", "", integrity, err) || !jf::object(root, "noise", "", noise, err))
    return false;
  IntegrityFields fields(integrity, noise, err);
  protocol::visit_fields(c.integrity, fields);
  if (!fields.ok()) return false;
  if (!(c.integrity.incl_temp_min_c < c.integrity.incl_temp_max_c)) {
    err = "integrity.incl_temp_min_c must be below incl_temp_max_c";
    return false;
  }
  c.noise.sigma_floor_rad = c.integrity.sigma_floor_arcsec * kRadPerArcsec;
  return true;
}

bool parse_object(const json& root, Config& c, std::string& err) {
  double m[9];
  bool present = false;
  // c_sa: row-major 3x3.
  if (const auto it = root.find("c_sa"); it != root.end() && !it->is_null()) {
    if (!it->is_array() || it->size() != 3) {
      err = "c_sa must be a 3x3 array (rows)";
      return false;
    }
    for (int r = 0; r < 3; ++r) {
      const json& row = (*it)[static_cast<std::size_t>(r)];
      if (!row.is_array() || row.size() != 3) {
        err = "c_sa[" + std::to_string(r) + "] must be an array of 3 numbers";
        return false;
      }
      for (int k = 0; k < 3; ++k) {
        const json& e = row[static_cast<std::size_t>(k)];
        if (!e.is_number() || !std::isfinite(e.get<double>())) {
          err = "c_sa[" + std::to_string(r) + "][" + std::to_string(k) + "] must be a finite number";
          return false;
        }
        c.c_sa(r, k) = e.get<double>();
      }
    }
    // A rotation, to a tolerance that allows printed values.
    if ((c.c_sa * c.c_sa.transpose() - Mat3::Identity()).norm() > 1e-6 || c.c_sa.determinant() < 0) {
      err = "c_sa must be a proper rotation matrix (orthonormal, det +1)";
      return false;
    }
  }
  const json* o = nullptr;
  if (!jf::object(root, "deflection", "", o, err)) return false;
  if (o) {
    if (!jf::number_into(*o, "xi_arcsec", "deflection.", c.xi_arcsec, err) ||
        !jf::number_into(*o, "eta_arcsec", "deflection.", c.eta_arcsec, err)) {
      return false;
    }
  }
  if (!jf::object(root, "calibration", "", o, err)) return false;
  if (o) {
    const std::string p = "calibration.";
    if (!jf::number_array(*o, "r_x", p, 3, m, present, err)) return false;
    if (present) c.incl.r_x_rad = Vec3(m[0], m[1], m[2]);
    if (!jf::number_array(*o, "r_y", p, 3, m, present, err)) return false;
    if (present) c.incl.r_y_rad = Vec3(m[0], m[1], m[2]);
    if (!jf::number_into(*o, "dt_s", p, c.dt_s, err) ||
        !jf::number_into(*o, "dphi_rad", p, c.dphi_rad, err) ||
        !jf::number_into(*o, "T_cal_c", p, c.incl.t_cal_c, err)) {
      return false;
    }
    if (!jf::number_array(*o, "S", p, 2, c.incl.scale, present, err) ||
        !jf::number_array(*o, "K_S", p, 2, c.incl.k_scale_per_c, present, err) ||
        !jf::number_array(*o, "K_Z", p, 2, c.incl.k_zero_rad_per_c, present, err)) {
      return false;
    }
  }
  if (!jf::object(root, "eop", "", o, err)) return false;
  if (o) {
    double xp = 0, yp = 0, dx = 0, dy = 0;
    if (!jf::number_into(*o, "dut1_s", "eop.", c.eop.dut1_s, err) ||
        !jf::number_into(*o, "xp_arcsec", "eop.", xp, err) ||
        !jf::number_into(*o, "yp_arcsec", "eop.", yp, err) ||
        !jf::number_into(*o, "dx_mas", "eop.", dx, err) ||
        !jf::number_into(*o, "dy_mas", "eop.", dy, err)) {
      return false;
    }
    if (std::fabs(c.eop.dut1_s) > 1.0) {
      err = "eop.dut1_s must be within +-1 s";
      return false;
    }
    c.eop.xp_rad = xp * kRadPerArcsec;
    c.eop.yp_rad = yp * kRadPerArcsec;
    c.eop.dx_rad = dx * kRadPerArcsec * 1e-3;
    c.eop.dy_rad = dy * kRadPerArcsec * 1e-3;
  }
  if (!jf::object(root, "atmosphere", "", o, err)) return false;
  if (o) {
    const std::string p = "atmosphere.";
    if (!jf::number_into(*o, "pressure_hpa", p, c.atmosphere.pressure_hpa, err) ||
        !jf::number_into(*o, "temp_c", p, c.atmosphere.temp_c, err) ||
        !jf::number_into(*o, "rh", p, c.atmosphere.rh, err) ||
        !jf::number_into(*o, "wavelength_um", p, c.atmosphere.wavelength_um, err)) {
      return false;
    }
    if (c.atmosphere.pressure_hpa < 0.0 || c.atmosphere.rh < 0.0 || c.atmosphere.rh > 1.0 ||
        c.atmosphere.wavelength_um <= 0.0 || c.atmosphere.temp_c < -150.0) {
      err = "atmosphere: pressure_hpa >= 0, 0 <= rh <= 1, wavelength_um > 0, temp_c >= -150";
      return false;
    }
    if (const auto it = o->find("model"); it != o->end() && !it->is_null()) {
      const std::string mdl = it->is_string() ? it->get<std::string>() : "";
      if (mdl == "refco") {
        c.atmosphere.model = astro::RefractionModel::kRefco;
      } else if (mdl == "bennett") {
        c.atmosphere.model = astro::RefractionModel::kBennett;
      } else {
        err = "atmosphere.model must be \"refco\" or \"bennett\"";
        return false;
      }
    }
  }
  if (!jf::object(root, "noise", "", o, err)) return false;
  if (o) {
    double ss = c.noise.sigma_star_rad / kRadPerArcsec, si = c.noise.sigma_incl_rad / kRadPerArcsec;
    if (!jf::number_into(*o, "sigma_star_arcsec", "noise.", ss, err) ||
        !jf::number_into(*o, "sigma_incl_arcsec", "noise.", si, err)) {
      return false;
    }
    if (ss < 0 || si < 0) {
      err = "noise sigmas must be >= 0";
      return false;
    }
    c.noise.sigma_star_rad = ss * kRadPerArcsec;
    c.noise.sigma_incl_rad = si * kRadPerArcsec;
  }
  if (const auto it = root.find("body"); it != root.end() && !it->is_null()) {
    if (!it->is_string() || it->get<std::string>() != "earth") {
      err = "body: only \"earth\" is supported";
      return false;
    }
    c.body = "earth";
  }
  return parse_integrity(root, c, err);
}

}  // namespace

ConfigParseResult parse_config(std::string_view text, Config& out, CalibrationRanges ranges) {
  ConfigParseResult r;
  json root;
  try {
    root = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    r.error = std::string("config: not valid JSON: ") + e.what();
    return r;
  }
  if (!root.is_object()) {
    r.error = "config: the top level must be a JSON object";
    return r;
  }
  Config c;
  std::string err;
  if (!parse_object(root, c, err)) {
    r.error = "config: " + err;
    return r;
  }
  if (ranges == CalibrationRanges::kFirmware) {
    if (const std::string e = calibration_range_error(calibration_settings(c)); !e.empty()) {
      r.error = "config: " + e;
      return r;
    }
  }
  out = c;
  r.ok = true;
  return r;
}

ConfigParseResult load_config_file(const std::string& path, Config& out, CalibrationRanges ranges) {
  std::ifstream in(path);
  if (!in) return ConfigParseResult{false, "config: cannot open " + path};
  std::stringstream ss;
  ss << in.rdbuf();
  ConfigParseResult r = parse_config(ss.str(), out, ranges);
  if (!r.ok) r.error = path + ": " + r.error;
  return r;
}

}  // namespace dss::host
