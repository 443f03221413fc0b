#include "host/config.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "host/calibration_settings.hpp"
#include "host/input_fields.hpp"
#include "host/validated_json.hpp"

namespace dss::host {

namespace {

using nlohmann::json;

// "integrity" and noise.sigma_floor_arcsec (docs/integrity.md): the firmware's IntegritySettings,
// each field range-checked by the input table (its ranges are SET_INTEGRITY's).
bool parse_integrity(const json& root, FieldReader& in, Config& c) {
  protocol::IntegritySettings& g = c.integrity;
  const json* o = nullptr;
  if (!in.object(root, "", "integrity", o)) return false;
  if (o) {
    const std::string p = "integrity";
    if (!in.number_into(*o, p, "p_false_alarm", g.p_false_alarm) ||
        !in.number_into(*o, p, "integrity_risk", g.integrity_risk) ||
        !in.number_into(*o, p, "p_fault_per_star", g.p_fault_per_star) ||
        !in.number_into(*o, p, "incl_temp_min_c", g.incl_temp_min_c) ||
        !in.number_into(*o, p, "incl_temp_max_c", g.incl_temp_max_c))
      return false;
    std::optional<std::int64_t> n;
    if (!in.integer(*o, p, "max_excluded", n)) return false;
    if (n) g.max_excluded = static_cast<std::uint8_t>(*n);
    n.reset();
    if (!in.integer(*o, p, "incl_frozen_frames", n)) return false;
    if (n) g.incl_frozen_frames = static_cast<std::uint8_t>(*n);
    if (!(g.incl_temp_min_c < g.incl_temp_max_c))
      return in.fail("integrity.incl_temp_min_c", "integrity.incl_temp_min_c must be below incl_temp_max_c");
  }
  if (const auto it = root.find("noise"); it != root.end() && it->is_object() &&
                                          !in.number_into(*it, "noise", "sigma_floor_arcsec", g.sigma_floor_arcsec))
    return false;
  c.noise.sigma_floor_rad = g.sigma_floor_arcsec * kRadPerArcsec;
  return true;
}

// "deflection": fixed xi, eta (arcsec), or "source": "model" (docs/gravity.md), not both.
bool parse_deflection(const json& o, FieldReader& in, Config& c) {
  if (!in.number_into(o, "deflection", "xi_arcsec", c.xi_arcsec) ||
      !in.number_into(o, "deflection", "eta_arcsec", c.eta_arcsec))
    return false;
  std::optional<std::string> source;
  if (!in.string(o, "deflection", "source", source)) return false;
  c.deflection_from_model = source && *source == "model";
  if (c.deflection_from_model && (o.contains("xi_arcsec") || o.contains("eta_arcsec")))
    return in.fail("deflection.source", "deflection: give xi_arcsec and eta_arcsec, or source \"model\", not both");
  return true;
}

// "calibration_cov": names (in the flight code's order), optional units, the 14 x 14 matrix; each
// variance within its parameter's firmware half-range squared (a unit slip, arcsec for rad, shows).
bool parse_calibration_cov(const json& root, FieldReader& in, Config& c) {
  const json* o = nullptr;
  if (!in.object(root, "", "calibration_cov", o)) return false;
  if (!o) return true;
  const std::string p = "calibration_cov";
  bool names = false, units = false, matrix = false;
  std::vector<double> v;
  if (!in.name_list(*o, p, "names", names) || !in.name_list(*o, p, "units", units) ||
      !in.square_matrix(*o, p, "matrix", v, matrix))
    return false;
  if (!names) return in.fail(p, "calibration_cov needs \"names\" (the parameters of its rows, in order)");
  if (!matrix) return in.fail(p, "calibration_cov needs \"matrix\" (14 rows of 14 numbers)");
  CalibrationCovMatrix m;
  for (int r = 0; r < kCalibrationParams; ++r)
    for (int k = 0; k < kCalibrationParams; ++k) m(r, k) = v[static_cast<std::size_t>(r * kCalibrationParams + k)];
  if (const std::string why = calibration_cov_error(m); !why.empty()) return in.fail(p + ".matrix", why);
  c.calibration_cov.present = true;
  c.calibration_cov.p = 0.5 * (m + m.transpose());
  return true;
}

bool parse_object(const json& root, FieldReader& in, Config& c) {
  if (!in.known_keys(root, "")) return false;
  double m[9];
  bool present = false;
  double rows[3][3];
  if (!in.matrix3(root, "", "c_sa", rows, present)) return false;
  if (present) {
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) c.c_sa(r, k) = rows[r][k];
    // A rotation, to a tolerance that allows printed values.
    if ((c.c_sa * c.c_sa.transpose() - Mat3::Identity()).norm() > 1e-6 || c.c_sa.determinant() < 0)
      return in.fail("c_sa", "c_sa must be a proper rotation matrix (orthonormal, det +1)");
  }
  const json* o = nullptr;
  if (!in.object(root, "", "deflection", o)) return false;
  if (o && !parse_deflection(*o, in, c)) return false;
  if (!in.object(root, "", "calibration", o)) return false;
  if (o) {
    const std::string p = "calibration";
    if (!in.numbers(*o, p, "r_x", m, present)) return false;
    if (present) c.incl.r_x_rad = Vec3(m[0], m[1], m[2]);
    if (!in.numbers(*o, p, "r_y", m, present)) return false;
    if (present) c.incl.r_y_rad = Vec3(m[0], m[1], m[2]);
    if (!in.number_into(*o, p, "dt_s", c.dt_s) || !in.number_into(*o, p, "dphi_rad", c.dphi_rad) ||
        !in.number_into(*o, p, "T_cal_c", c.incl.t_cal_c) ||
        !in.numbers(*o, p, "S", c.incl.scale, present) ||
        !in.numbers(*o, p, "K_S", c.incl.k_scale_per_c, present) ||
        !in.numbers(*o, p, "K_Z", c.incl.k_zero_rad_per_c, present))
      return false;
  }
  if (!parse_calibration_cov(root, in, c)) return false;
  if (!in.object(root, "", "eop", o)) return false;
  if (o) {
    double xp = 0, yp = 0, dx = 0, dy = 0;
    if (!in.number_into(*o, "eop", "dut1_s", c.eop.dut1_s) ||
        !in.number_into(*o, "eop", "xp_arcsec", xp) || !in.number_into(*o, "eop", "yp_arcsec", yp) ||
        !in.number_into(*o, "eop", "dx_mas", dx) || !in.number_into(*o, "eop", "dy_mas", dy))
      return false;
    c.eop.xp_rad = xp * kRadPerArcsec;
    c.eop.yp_rad = yp * kRadPerArcsec;
    c.eop.dx_rad = dx * kRadPerArcsec * 1e-3;
    c.eop.dy_rad = dy * kRadPerArcsec * 1e-3;
  }
  if (!in.object(root, "", "atmosphere", o)) return false;
  if (o) {
    const std::string p = "atmosphere";
    std::optional<std::string> model;
    if (!in.number_into(*o, p, "pressure_hpa", c.atmosphere.pressure_hpa) ||
        !in.number_into(*o, p, "temp_c", c.atmosphere.temp_c) ||
        !in.number_into(*o, p, "rh", c.atmosphere.rh) ||
        !in.number_into(*o, p, "wavelength_um", c.atmosphere.wavelength_um) ||
        !in.string(*o, p, "model", model))
      return false;
    if (model)
      c.atmosphere.model = *model == "bennett" ? astro::RefractionModel::kBennett
                                               : astro::RefractionModel::kRefco;
  }
  if (!in.object(root, "", "noise", o)) return false;
  if (o) {
    double ss = c.noise.sigma_star_rad / kRadPerArcsec, si = c.noise.sigma_incl_rad / kRadPerArcsec;
    if (!in.number_into(*o, "noise", "sigma_star_arcsec", ss) ||
        !in.number_into(*o, "noise", "sigma_incl_arcsec", si))
      return false;
    c.noise.sigma_star_rad = ss * kRadPerArcsec;
    c.noise.sigma_incl_rad = si * kRadPerArcsec;
  }
  std::optional<std::string> body;
  if (!in.string(root, "", "body", body)) return false;
  if (body) {
    c.body = *body;
    c.body_in_file = true;
    if (!astro::body_from_name(c.body, c.body_id)) return in.fail("body", "unknown body '" + c.body + "'");
  }
  double height_m = 0.0;
  if (root.contains("height_m")) {
    if (!in.number_into(root, "", "height_m", height_m)) return false;
    c.height_m = height_m;
  }
  if (astro::body(c.body_id).atmosphere == astro::AtmosphereKind::kNone && c.atmosphere.pressure_hpa != 0.0)
    return in.fail("atmosphere.pressure_hpa", "the " + c.body + " has no atmosphere: the pressure must be 0");
  return parse_integrity(root, in, c);
}

}  // namespace

ConfigParseResult parse_config(std::string_view text, Config& out, CalibrationRanges ranges) {
  ConfigParseResult r;
  json root;
  KeyLines lines;
  if (const JsonParseResult p = parse_json_checked(text, root, &lines); !p.ok) {
    r.error = "config: " + p.error;
    return r;
  }
  if (!root.is_object()) {
    r.error = "config: the top level must be a JSON object";
    return r;
  }
  Config c;
  FieldReader in(InputFile::kConfig, &lines);
  if (ranges == CalibrationRanges::kUnchecked) in.skip_calibration_ranges();
  if (!parse_object(root, in, c)) {
    r.error = "config: " + in.error();
    return r;
  }
  for (const std::string& w : in.warnings()) r.warnings.push_back("config: " + w);
  out = c;
  r.ok = true;
  return r;
}

ConfigParseResult load_config_file(const std::string& path, Config& out, CalibrationRanges ranges) {
  std::ifstream in(path);
  if (!in || std::filesystem::is_directory(path)) {
    ConfigParseResult bad;
    bad.error = "config: cannot open " + path + (in ? ": is a directory" : "");
    return bad;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  ConfigParseResult r = parse_config(ss.str(), out, ranges);
  if (!r.ok) r.error = path + ": " + r.error;
  for (const std::string& w : r.warnings) std::fprintf(stderr, "dss: %s: %s\n", path.c_str(), w.c_str());
  return r;
}

}  // namespace dss::host
