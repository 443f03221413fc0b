#include "host/observation_log.hpp"

#include <cmath>
#include <cstdio>

#include "host/json_fields.hpp"

namespace dss::host {

namespace {

using nlohmann::json;
namespace jf = json_fields;

constexpr std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

bool digits(std::string_view s, std::size_t pos, std::size_t n, int& out) {
  if (pos + n > s.size()) return false;
  int v = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const char c = s[pos + i];
    if (c < '0' || c > '9') return false;
    v = v * 10 + (c - '0');
  }
  out = v;
  return true;
}

bool is_leap_year(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

}  // namespace

bool parse_iso8601_utc(std::string_view s, astro::UtcTime& out, const astro::LeapSecondTable& table) {
  int y, mo, d, h, mi, sec;
  if (!digits(s, 0, 4, y) || s.size() < 20 || s[4] != '-' || !digits(s, 5, 2, mo) || s[7] != '-' ||
      !digits(s, 8, 2, d) || (s[10] != 'T' && s[10] != 't') || !digits(s, 11, 2, h) ||
      s[13] != ':' || !digits(s, 14, 2, mi) || s[16] != ':' || !digits(s, 17, 2, sec)) {
    return false;
  }
  static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (mo < 1 || mo > 12 || d < 1) return false;
  const int mdays = kDays[mo - 1] + (mo == 2 && is_leap_year(y) ? 1 : 0);
  if (d > mdays || h > 23 || mi > 59 || sec > 60) return false;
  std::size_t pos = 19;
  std::int64_t frac_us = 0;
  if (pos < s.size() && s[pos] == '.') {
    ++pos;
    const std::size_t start = pos;
    double scale = 1e5;
    double rounding = 0.0;
    while (pos < s.size() && s[pos] >= '0' && s[pos] <= '9') {
      const int dig = s[pos] - '0';
      if (pos - start < 6) {
        frac_us += static_cast<std::int64_t>(dig * scale);
        scale /= 10.0;
      } else if (pos - start == 6) {
        rounding = dig >= 5 ? 1.0 : 0.0;
      }
      ++pos;
    }
    if (pos == start) return false;
    frac_us += static_cast<std::int64_t>(rounding);
  }
  if (pos + 1 != s.size() || (s[pos] != 'Z' && s[pos] != 'z')) return false;
  const std::int64_t day = days_from_civil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d));
  astro::UtcTime t;
  if (sec == 60) {
    // Only the last minute of a day that ends with a leap second has a second 60.
    if (h != 23 || mi != 59 || !table.leap_second_at_end_of_day(day * 86400)) return false;
    t.leap_second = true;
    t.t_utc_us = (day * 86400 + 86399) * 1000000LL + frac_us;
  } else {
    t.t_utc_us = (day * 86400 + h * 3600 + mi * 60 + sec) * 1000000LL + frac_us;
  }
  if (frac_us >= 1000000) return false;  // .9999995 rounds up: not representable here
  out = t;
  return true;
}

std::string format_iso8601_utc(const astro::UtcTime& t) {
  std::int64_t us = t.t_utc_us;
  std::int64_t day = us / 86400000000LL;
  if (us < 0 && us % 86400000000LL != 0) --day;
  std::int64_t rem = us - day * 86400000000LL;
  // Civil from days (inverse of days_from_civil).
  std::int64_t z = day + 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  std::int64_t y = static_cast<std::int64_t>(yoe) + era * 400;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  const unsigned d = doy - (153 * mp + 2) / 5 + 1;
  const unsigned m = mp < 10 ? mp + 3 : mp - 9;
  y += (m <= 2);
  const int h = static_cast<int>(rem / 3600000000LL);
  rem -= static_cast<std::int64_t>(h) * 3600000000LL;
  const int mi = static_cast<int>(rem / 60000000LL);
  rem -= static_cast<std::int64_t>(mi) * 60000000LL;
  int sec = static_cast<int>(rem / 1000000LL);
  const int frac = static_cast<int>(rem % 1000000LL);
  if (t.leap_second) sec = 60;
  char buf[40];
  if (frac % 1000 == 0) {
    std::snprintf(buf, sizeof buf, "%04lld-%02u-%02uT%02d:%02d:%02d.%03dZ", static_cast<long long>(y), m,
                  d, h, mi, sec, frac / 1000);
  } else {
    std::snprintf(buf, sizeof buf, "%04lld-%02u-%02uT%02d:%02d:%02d.%06dZ", static_cast<long long>(y), m,
                  d, h, mi, sec, frac);
  }
  return buf;
}

namespace {

bool parse_star(const json& js, std::size_t index, StarRecord& star, std::string& err) {
  const std::string p = "stars[" + std::to_string(index) + "].";
  if (!js.is_object()) {
    err = "stars[" + std::to_string(index) + "] must be an object";
    return false;
  }
  double v[3];
  bool present = false;
  if (!jf::number_array(js, "v", p, 3, v, present, err)) return false;
  if (!present) {
    err = p + "v is missing";
    return false;
  }
  const Vec3 vv(v[0], v[1], v[2]);
  const double norm = vv.norm();
  if (!(norm > 0.5 && norm < 1.5)) {
    err = p + "v must be a unit vector";
    return false;
  }
  star.v_s = vv / norm;
  std::optional<std::int64_t> id;
  if (!jf::integer(js, "id", p, 0, 0xFFFFFFFFLL, id, err)) return false;
  if (id) star.id = static_cast<std::uint32_t>(*id);
  if (!jf::number(js, "ra", p, star.ra_deg, err) || !jf::number(js, "dec", p, star.dec_deg, err) ||
      !jf::number(js, "pmra", p, star.pmra_mas_per_yr, err) ||
      !jf::number(js, "pmdec", p, star.pmdec_mas_per_yr, err) ||
      !jf::number(js, "plx", p, star.plx_mas, err) || !jf::number(js, "mag", p, star.mag, err)) {
    return false;
  }
  if (star.ra_deg.has_value() != star.dec_deg.has_value()) {
    err = p + "ra and dec must be given together";
    return false;
  }
  if (star.dec_deg && std::fabs(*star.dec_deg) > 90.0) {
    err = p + "dec must be within +-90 deg";
    return false;
  }
  if (star.plx_mas && *star.plx_mas < 0.0) {
    err = p + "plx must be >= 0";
    return false;
  }
  return true;
}

bool parse_frame(const json& root, const astro::LeapSecondTable& table, ObservationFrame& f,
                 std::string& err) {
  if (!root.is_object()) {
    err = "a frame must be a JSON object";
    return false;
  }
  const auto t = root.find("t");
  if (t == root.end() || !t->is_string()) {
    err = "t (ISO 8601 UTC string) is missing";
    return false;
  }
  f.t = t->get<std::string>();
  if (!parse_iso8601_utc(f.t, f.utc, table)) {
    err = "t \"" + f.t + "\" is not ISO 8601 UTC (YYYY-MM-DDThh:mm:ss[.fff]Z)";
    return false;
  }
  const auto stars = root.find("stars");
  if (stars == root.end() || !stars->is_array()) {
    err = "stars (array) is missing";
    return false;
  }
  f.stars.resize(stars->size());
  for (std::size_t i = 0; i < stars->size(); ++i) {
    if (!parse_star((*stars)[i], i, f.stars[i], err)) return false;
  }
  const json* incl = nullptr;
  if (!jf::object(root, "incl", "", incl, err)) return false;
  if (incl) {
    InclRecord r;
    std::optional<double> x, y;
    if (!jf::number(*incl, "x_deg", "incl.", x, err) || !jf::number(*incl, "y_deg", "incl.", y, err) ||
        !jf::number(*incl, "temp_c", "incl.", r.temp_c, err)) {
      return false;
    }
    if (!x || !y) {
      err = "incl needs x_deg and y_deg";
      return false;
    }
    if (r.temp_c && !(*r.temp_c >= kMinInclTempC && *r.temp_c <= kMaxInclTempC)) {
      char msg[96];
      std::snprintf(msg, sizeof msg, "incl.temp_c = %g is outside [%g, %g] deg C", *r.temp_c,
                    kMinInclTempC, kMaxInclTempC);
      err = msg;
      return false;
    }
    r.x_deg = *x;
    r.y_deg = *y;
    f.incl = r;
  }
  double q[4];
  bool present = false;
  if (!jf::number_array(root, "q_si", "", 4, q, present, err)) return false;
  if (present) {
    const Quat qq(q[0], q[1], q[2], q[3]);
    if (!(qq.norm() > 0.5 && qq.norm() < 1.5)) {
      err = "q_si must be a unit quaternion (scalar first)";
      return false;
    }
    f.q_si = qq.normalized();
  }
  std::optional<std::int64_t> orientation;
  if (!jf::integer(root, "orientation", "", INT32_MIN, INT32_MAX, orientation, err)) return false;
  if (orientation) f.orientation = static_cast<std::int32_t>(*orientation);
  return true;
}

}  // namespace

LogLineResult parse_observation_line(std::string_view line, int line_number,
                                     const astro::LeapSecondTable& table) {
  LogLineResult r;
  const std::string where = "line " + std::to_string(line_number) + ": ";
  json root;
  try {
    root = json::parse(line.begin(), line.end());
  } catch (const json::parse_error& e) {
    r.error = where + "not valid JSON (" + e.what() + ")";
    return r;
  }
  if (root.is_object()) {
    const auto t = root.find("t");
    if (t != root.end() && t->is_string()) r.t = t->get<std::string>();
  }
  ObservationFrame f;
  f.line = line_number;
  std::string err;
  if (!parse_frame(root, table, f, err)) {
    r.error = where + err;
    return r;
  }
  r.frame = std::move(f);
  return r;
}

bool ObservationLogReader::next(LogLineResult& out) {
  std::string line;
  while (std::getline(in_, line)) {
    ++line_;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    out = parse_observation_line(line, line_, table_);
    if (!out.frame) ++malformed_;
    return true;
  }
  return false;
}

}  // namespace dss::host
