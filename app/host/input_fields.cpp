#include "host/input_fields.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "core/calibration_covariance.hpp"
#include "host/observation_log.hpp"
#include "protocol/settings.hpp"

namespace dss::host {

namespace {

using nlohmann::json;

struct Range {
  double lo, hi;
};

// The ranges of a firmware settings group, in its field-list order.
class RangeCollector {
 public:
  void f64(double&, double lo, double hi) { ranges.push_back({lo, hi}); }
  void u8(std::uint8_t&, std::uint8_t lo, std::uint8_t hi) { ranges.push_back({1.0 * lo, 1.0 * hi}); }
  void u32(std::uint32_t&, std::uint32_t lo, std::uint32_t hi) {
    ranges.push_back({1.0 * lo, 1.0 * hi});
  }
  std::vector<Range> ranges;
};

template <class Group>
std::vector<Range> firmware_ranges() {
  Group g{};
  RangeCollector c;
  protocol::visit_fields(g, c);
  return c.ranges;
}

constexpr const char* kFirmware = "firmware (protocol/settings.hpp)";

InputField obj(std::string path, std::string meaning) {
  return {std::move(path), FieldKind::kObject, 0, "", 0, 0, "", "", std::move(meaning)};
}
InputField num(std::string path, std::string unit, Range r, std::string source, std::string meaning) {
  return {std::move(path), FieldKind::kNumber, 0, std::move(unit), r.lo, r.hi, "", std::move(source),
          std::move(meaning)};
}
InputField arr(std::string path, int n, std::string unit, Range r, std::string source,
               std::string meaning) {
  return {std::move(path), FieldKind::kNumberArray, n, std::move(unit), r.lo, r.hi, "",
          std::move(source), std::move(meaning)};
}

std::vector<InputField> make_config_fields() {
  const auto cal = firmware_ranges<protocol::CalibrationSettings>();
  const auto eop = firmware_ranges<protocol::EopSettings>();
  const auto atm = firmware_ranges<protocol::AtmosphereSettings>();
  const auto noise = firmware_ranges<protocol::NoiseSettings>();
  const auto mount = firmware_ranges<protocol::MountSettings>();
  const auto defl = firmware_ranges<protocol::DeflectionSettings>();
  const auto integ = firmware_ranges<protocol::IntegritySettings>();
  std::vector<InputField> t;
  t.push_back({"c_sa", FieldKind::kMatrix3, 9, "", mount[0].lo, mount[0].hi, "", kFirmware,
               "F_A -> F_S rotation, row-major (a proper rotation to 1e-6)"});
  t.push_back(obj("deflection", "deflection of the vertical"));
  t.push_back(num("deflection.xi_arcsec", "arcsec", defl[0], kFirmware, "north component"));
  t.push_back(num("deflection.eta_arcsec", "arcsec", defl[1], kFirmware, "east component"));
  t.push_back({"deflection.source", FieldKind::kString, 0, "", 0, 0, "fixed|model", "host",
               "model: the body's gravity model at each fix, with its uncertainty (docs/gravity.md)"});
  t.push_back(obj("calibration", "inclinometer and timing calibration (docs/calibration.md)"));
  t.push_back(arr("calibration.r_x", 3, "rad", cal[0], kFirmware, "x-axis misalignment"));
  t.push_back(arr("calibration.r_y", 3, "rad", cal[3], kFirmware, "y-axis misalignment"));
  t.push_back(num("calibration.dt_s", "s", cal[6], kFirmware, "timing offset (true - stamped)"));
  t.push_back(num("calibration.dphi_rad", "rad", cal[7], kFirmware, "latitude bias"));
  t.push_back(arr("calibration.S", 2, "", cal[8], kFirmware, "inclinometer scale factors"));
  t.push_back(arr("calibration.K_S", 2, "1/deg C", cal[10], kFirmware, "scale temperature coefficients"));
  t.push_back(arr("calibration.K_Z", 2, "rad/deg C", cal[12], kFirmware, "zero temperature coefficients"));
  t.push_back(num("calibration.T_cal_c", "deg C", cal[14], kFirmware, "reference temperature"));
  std::string names, units;
  for (int i = 0; i < kCalibrationParams; ++i) {
    names.append(i ? "|" : "").append(kCalibrationParamNames[static_cast<std::size_t>(i)]);
    units.append(i ? "|" : "").append(kCalibrationParamUnits[static_cast<std::size_t>(i)]);
  }
  t.push_back(obj("calibration_cov", "the calibration's 14 x 14 covariance, as dss calibrate writes it "
                                     "(docs/calibration.md): fixes add its effect to their covariance"));
  t.push_back({"calibration_cov.names", FieldKind::kNameList, kCalibrationParams, "", 0, 0, names, "host",
               "the parameters of the rows and columns, in this order"});
  t.push_back({"calibration_cov.units", FieldKind::kNameList, kCalibrationParams, "", 0, 0, units, "host",
               "their units (optional; checked when given)"});
  // Each element bounded by the largest variance: dt's (60 s)^2; each variance also by its own
  // parameter's firmware half-range squared (config.cpp).
  t.push_back({"calibration_cov.matrix", FieldKind::kSquareMatrix, kCalibrationParams, "unit_i unit_j",
               -3600.0, 3600.0, "", "host: firmware calibration ranges",
               "symmetric, positive semi-definite; 1 sigma within each parameter's firmware half-range"});
  t.push_back(obj("eop", "Earth orientation parameters (IERS Bulletin A)"));
  t.push_back(num("eop.dut1_s", "s", eop[0], kFirmware, "UT1 - UTC"));
  t.push_back(num("eop.xp_arcsec", "arcsec", eop[1], kFirmware, "polar motion x"));
  t.push_back(num("eop.yp_arcsec", "arcsec", eop[2], kFirmware, "polar motion y"));
  t.push_back(num("eop.dx_mas", "mas", eop[3], kFirmware, "celestial pole offset dX"));
  t.push_back(num("eop.dy_mas", "mas", eop[4], kFirmware, "celestial pole offset dY"));
  t.push_back(obj("atmosphere", "refraction (pressure_hpa 0: none)"));
  t.push_back(num("atmosphere.pressure_hpa", "hPa", atm[0], kFirmware, "pressure at the sextant"));
  t.push_back(num("atmosphere.temp_c", "deg C", atm[1], kFirmware, "air temperature"));
  t.push_back(num("atmosphere.rh", "", atm[2], kFirmware, "relative humidity (0..1)"));
  t.push_back(num("atmosphere.wavelength_um", "um", atm[3], kFirmware, "effective wavelength"));
  t.push_back({"atmosphere.model", FieldKind::kString, 0, "", 0, 0, "refco|bennett", kFirmware,
               "refraction model (on Mars the CO2 model of docs/bodies.md always)"});
  t.push_back(obj("noise", "measurement noise (1 sigma per axis)"));
  t.push_back(num("noise.sigma_star_arcsec", "arcsec", noise[0], kFirmware, "star direction noise"));
  t.push_back(num("noise.sigma_incl_arcsec", "arcsec", noise[1], kFirmware, "inclinometer noise"));
  t.push_back(num("noise.sigma_floor_arcsec", "arcsec", integ[4], kFirmware,
                  "error common to every frame of one orientation"));
  t.push_back(obj("integrity", "fault detection, exclusion and protection level (docs/integrity.md)"));
  t.push_back(num("integrity.p_false_alarm", "", integ[0], kFirmware, "false-alarm probability of the test"));
  t.push_back(num("integrity.integrity_risk", "", integ[1], kFirmware, "risk behind the protection level"));
  t.push_back(num("integrity.p_fault_per_star", "", integ[2], kFirmware, "prior fault probability of a star"));
  t.push_back({"integrity.max_excluded", FieldKind::kInteger, 0, "", integ[3].lo, integ[3].hi, "", kFirmware,
               "stars that may be excluded per fix"});
  t.push_back(num("integrity.incl_temp_min_c", "deg C", integ[5], kFirmware, "lowest calibrated inclinometer temperature"));
  t.push_back(num("integrity.incl_temp_max_c", "deg C", integ[6], kFirmware, "highest calibrated inclinometer temperature"));
  t.push_back({"integrity.incl_frozen_frames", FieldKind::kInteger, 0, "", integ[7].lo, integ[7].hi, "", kFirmware,
               "identical readings in a row that mean frozen (0: off)"});
  t.push_back({"body", FieldKind::kString, 0, "", 0, 0, "earth|mars|moon", "host",
               "the body the sextant is on (docs/bodies.md)"});
  t.push_back(num("height_m", "m", {-10000.0, 30000.0}, "host: below the Hellas floor to above Olympus Mons",
                  "observer height above the body's reference surface"));
  return t;
}

std::vector<InputField> make_log_fields() {
  constexpr const char* kSky = "host: physical bounds";
  std::vector<InputField> t;
  t.push_back({"t", FieldKind::kString, 0, "UTC", 0, 0, "", "host: leap-second table span",
               "frame time, ISO 8601 with Z, inside the leap-second table's span"});
  t.push_back({"stars", FieldKind::kArray, 0, "", 0, 0, "", "", "the frame's stars"});
  t.push_back({"stars[].id", FieldKind::kInteger, 0, "", 0, 4294967295.0, "", "host: u32",
               "catalog id (HIP) for the built-in catalog"});
  t.push_back(arr("stars[].v", 3, "", {-1.5, 1.5}, "host: a unit vector to 0.5",
                  "measured apparent direction in F_S (normalised on reading)"));
  t.push_back(num("stars[].ra", "deg", {0.0, 360.0}, kSky, "ICRS right ascension, J2000.0"));
  t.push_back(num("stars[].dec", "deg", {-90.0, 90.0}, kSky, "ICRS declination, J2000.0"));
  // Barnard's star, the fastest, moves 10.4 arcsec/yr; Proxima Centauri, the nearest, 768 mas.
  t.push_back(num("stars[].pmra", "mas/yr", {-20000.0, 20000.0}, kSky, "proper motion mu_a cos(dec)"));
  t.push_back(num("stars[].pmdec", "mas/yr", {-20000.0, 20000.0}, kSky, "proper motion mu_d"));
  t.push_back(num("stars[].plx", "mas", {0.0, 1000.0}, kSky, "parallax"));
  t.push_back(num("stars[].mag", "mag", {-2.0, 30.0}, kSky, "visual magnitude (Sirius -1.46)"));
  t.push_back(obj("incl", "inclinometer reading"));
  t.push_back(num("incl.x_deg", "deg", {-90.0, 90.0}, kSky, "tilt about x"));
  t.push_back(num("incl.y_deg", "deg", {-90.0, 90.0}, kSky, "tilt about y"));
  t.push_back(num("incl.temp_c", "deg C", {kMinInclTempC, kMaxInclTempC}, "host: observation_log.hpp",
                  "inclinometer temperature (absent: T_cal_c)"));
  t.push_back(arr("q_si", 4, "", {-1.5, 1.5}, "host: a unit quaternion to 0.5",
                  "tracker attitude C_SI, scalar first (heading only)"));
  t.push_back({"orientation", FieldKind::kInteger, 0, "", -2147483648.0, 2147483647.0, "",
               "host: i32", "groups frames taken at one orientation"});
  return t;
}

// Array indices ("stars[3]") written as the table writes them ("stars[]").
std::string table_path(std::string_view path) {
  std::string out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    out += path[i];
    if (path[i] == '[') {
      while (i + 1 < path.size() && path[i + 1] != ']') ++i;
    }
  }
  return out;
}

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string parent_of(const std::string& table_full) {
  const auto dot = table_full.rfind('.');
  return dot == std::string::npos ? "" : table_full.substr(0, dot);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string format_value(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

const std::vector<InputField>& input_fields(InputFile file) {
  static const std::vector<InputField> config = make_config_fields();
  static const std::vector<InputField> log = make_log_fields();
  return file == InputFile::kConfig ? config : log;
}

const InputField* find_input_field(InputFile file, std::string_view path) {
  const std::string p = table_path(path);
  for (const InputField& f : input_fields(file))
    if (f.path == p) return &f;
  return nullptr;
}

std::string nearest_key(InputFile file, const std::string& parent, const std::string& key) {
  const std::string tparent = table_path(parent);
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, key.size() / 3) + 1;
  for (const InputField& f : input_fields(file)) {
    if (parent_of(f.path) != tparent) continue;
    const std::string name = tparent.empty() ? f.path : f.path.substr(tparent.size() + 1);
    const std::size_t d = edit_distance(key, name);
    if (d < best_d) best_d = d, best = name;
  }
  return best;
}

bool is_choice(const std::string& choices, const std::string& value) {
  std::size_t start = 0;
  while (start <= choices.size()) {
    const std::size_t bar = std::min(choices.find('|', start), choices.size());
    if (choices.compare(start, bar - start, value) == 0 && value.size() == bar - start) return true;
    start = bar + 1;
  }
  return false;
}

bool FieldReader::fail(const std::string& full_path, const std::string& what) {
  if (!error_.empty()) return false;
  std::string where;
  if (lines_) {
    // The line of the field's key, else of the nearest enclosing key.
    for (std::string p = table_path(full_path); !p.empty(); p = parent_of(p)) {
      if (const auto it = lines_->find(p); it != lines_->end()) {
        where = "line " + std::to_string(it->second) + ": ";
        break;
      }
    }
  }
  error_ = where + printable(what);
  return false;
}

bool FieldReader::known_keys(const json& obj, const std::string& path) {
  std::vector<std::string> ignored;  // top level: one warning for all of them
  for (const auto& item : obj.items()) {
    const std::string full = join(path, item.key());
    if (find_input_field(file_, full)) continue;
    const std::string near = nearest_key(file_, path, item.key());
    const std::string hint = near.empty() ? "" : " (did you mean \"" + near + "\"?)";
    if (path.empty()) {
      std::string quoted = printable(item.key());
      quoted.insert(0, 1, '"');
      quoted.append(1, '"').append(hint);
      ignored.push_back(std::move(quoted));
      continue;
    }
    return fail(full, "unknown key \"" + item.key() + "\" in " + path + hint);
  }
  if (ignored.size() == 1) warnings_.push_back("unknown top-level key " + ignored[0] + " ignored");
  if (ignored.size() > 1) {
    std::string list;
    for (const std::string& k : ignored) list.append(list.empty() ? "" : ", ").append(k);
    warnings_.push_back("unknown top-level keys ignored: " + list);
  }
  return true;
}

const InputField* FieldReader::spec(const std::string& full_path, FieldKind kind) {
  const InputField* f = find_input_field(file_, full_path);
  if (!f || f->kind != kind) {
    fail(full_path, full_path + ": not in the field table as read (internal)");
    return nullptr;
  }
  return f;
}

bool FieldReader::in_range(const InputField& f, const std::string& full_path, double v) {
  if (skip_calibration_ranges_ && f.path.rfind("calibration.", 0) == 0) return true;
  if (v >= f.lo && v <= f.hi) return true;
  const std::string unit = f.unit.empty() ? "" : " " + f.unit;
  const char* whose = f.source == kFirmware ? "the firmware's range " : "";
  return fail(full_path, full_path + " = " + format_value(v) + " is outside " + whose + "[" +
                             format_value(f.lo) +
                             ", " + format_value(f.hi) + "]" + unit);
}

bool FieldReader::element(const InputField& f, const std::string& full_path, const json& e,
                          double& out) {
  if (!e.is_number()) return fail(full_path, full_path + " must be a number");
  const double v = e.get<double>();
  if (!std::isfinite(v)) return fail(full_path, full_path + " must be finite");
  out = v;
  return in_range(f, full_path, v);
}

bool FieldReader::number(const json& obj, const std::string& path, const char* key,
                         std::optional<double>& out) {
  const std::string full = join(path, key);
  const InputField* f = spec(full, FieldKind::kNumber);
  if (!f) return false;
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return true;
  double v = 0.0;
  if (!element(*f, full, *it, v)) return false;
  out = v;
  return true;
}

bool FieldReader::number_into(const json& obj, const std::string& path, const char* key, double& out) {
  std::optional<double> v;
  if (!number(obj, path, key, v)) return false;
  if (v) out = *v;
  return true;
}

bool FieldReader::integer(const json& obj, const std::string& path, const char* key,
                          std::optional<std::int64_t>& out) {
  const std::string full = join(path, key);
  const InputField* f = spec(full, FieldKind::kInteger);
  if (!f) return false;
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return true;
  const std::string must = full + " must be an integer in [" + format_value(f->lo) + ", " +
                           format_value(f->hi) + "]";
  double d = 0.0;
  if (it->is_number_unsigned()) {
    const std::uint64_t u = it->get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(f->hi)) return fail(full, must);
    out = static_cast<std::int64_t>(u);
    return true;
  }
  if (it->is_number_integer()) {
    d = static_cast<double>(it->get<std::int64_t>());
  } else if (it->is_number_float()) {
    d = it->get<double>();
    if (!std::isfinite(d) || d != std::floor(d)) return fail(full, must);
  } else {
    return fail(full, must);
  }
  if (!(d >= f->lo && d <= f->hi)) return fail(full, must);
  out = it->is_number_integer() ? it->get<std::int64_t>() : static_cast<std::int64_t>(d);
  return true;
}

bool FieldReader::numbers(const json& obj, const std::string& path, const char* key, double* out,
                          bool& present) {
  present = false;
  const std::string full = join(path, key);
  const InputField* f = spec(full, FieldKind::kNumberArray);
  if (!f) return false;
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return true;
  const auto n = static_cast<std::size_t>(f->size);
  if (!it->is_array() || it->size() != n)
    return fail(full, full + " must be an array of " + std::to_string(n) + " numbers");
  for (std::size_t i = 0; i < n; ++i)
    if (!element(*f, full + "[" + std::to_string(i) + "]", (*it)[i], out[i])) return false;
  present = true;
  return true;
}

bool FieldReader::square_rows(const InputField& f, const std::string& full, const json& value,
                              std::size_t n, double* out) {
  const std::string shape = std::to_string(n) + "x" + std::to_string(n);
  if (!value.is_array() || value.size() != n) return fail(full, full + " must be a " + shape + " array (rows)");
  for (std::size_t r = 0; r < n; ++r) {
    const json& row = value[r];
    const std::string rp = full + "[" + std::to_string(r) + "]";
    if (!row.is_array() || row.size() != n)
      return fail(full, rp + " must be an array of " + std::to_string(n) + " numbers");
    for (std::size_t k = 0; k < n; ++k)
      if (!element(f, rp + "[" + std::to_string(k) + "]", row[k], out[r * n + k])) return false;
  }
  return true;
}

bool FieldReader::matrix3(const json& obj, const std::string& path, const char* key,
                          double (&out)[3][3], bool& present) {
  present = false;
  const std::string full = join(path, key);
  const InputField* f = spec(full, FieldKind::kMatrix3);
  if (!f) return false;
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return true;
  double rows[9];
  if (!square_rows(*f, full, *it, 3, rows)) return false;
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t k = 0; k < 3; ++k) out[r][k] = rows[r * 3 + k];
  present = true;
  return true;
}

bool FieldReader::square_matrix(const json& obj, const std::string& path, const char* key,
                                std::vector<double>& out, bool& present) {
  present = false;
  const std::string full = join(path, key);
  const InputField* f = spec(full, FieldKind::kSquareMatrix);
  if (!f) return false;
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return true;
  const auto n = static_cast<std::size_t>(f->size);
  out.assign(n * n, 0.0);
  if (!square_rows(*f, full, *it, n, out.data())) return false;
  present = true;
  return true;
}

bool FieldReader::name_list(const json& obj, const std::string& path, const char* key, bool& present) {
  present = false;
  const std::string full = join(path, key);
  const InputField* f = spec(full, FieldKind::kNameList);
  if (!f) return false;
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return true;
  std::string list = f->choices;
  std::replace(list.begin(), list.end(), '|', ',');
  const std::string must = full + " must be [" + list + "] in this order";
  if (!it->is_array() || it->size() != static_cast<std::size_t>(f->size)) return fail(full, must);
  std::string joined;
  for (std::size_t i = 0; i < it->size(); ++i) {
    if (!(*it)[i].is_string()) return fail(full, must);
    joined.append(i ? "|" : "").append((*it)[i].get<std::string>());
  }
  if (joined != f->choices) return fail(full, must);
  present = true;
  return true;
}

bool FieldReader::string(const json& obj, const std::string& path, const char* key,
                         std::optional<std::string>& out) {
  const std::string full = join(path, key);
  const InputField* f = spec(full, FieldKind::kString);
  if (!f) return false;
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return true;
  std::string list = f->choices;
  std::replace(list.begin(), list.end(), '|', ',');
  if (!it->is_string())
    return fail(full, full + " must be a string" + (list.empty() ? "" : " (one of " + list + ")"));
  const std::string v = it->get<std::string>();
  if (!f->choices.empty() && !is_choice(f->choices, v))
    return fail(full, full + " = \"" + v + "\" is not one of " + list);
  out = v;
  return true;
}

bool FieldReader::object(const json& obj, const std::string& path, const char* key,
                         const json*& out) {
  out = nullptr;
  const std::string full = join(path, key);
  if (!spec(full, FieldKind::kObject)) return false;
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return true;
  if (!it->is_object()) return fail(full, full + " must be an object");
  if (!known_keys(*it, full)) return false;
  out = &*it;
  return true;
}

bool FieldReader::array(const json& obj, const std::string& path, const char* key,
                        const json*& out) {
  out = nullptr;
  const std::string full = join(path, key);
  if (!spec(full, FieldKind::kArray)) return false;
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return true;
  if (!it->is_array()) return fail(full, full + " must be an array");
  out = &*it;
  return true;
}

}  // namespace dss::host
