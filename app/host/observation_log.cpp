#include "host/observation_log.hpp"

#include <cmath>
#include <cstdio>

#include "host/input_fields.hpp"
#include "host/validated_json.hpp"

namespace dss::host {

namespace {

using nlohmann::json;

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

bool parse_iso8601_utc(std::string_view s, astro::UtcTime& out, const astro::LeapSecondTable& table,
                       std::string* why) {
  const auto refuse = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  const std::string kNotIso = "is not ISO 8601 UTC (YYYY-MM-DDThh:mm:ss[.fff]Z)";
  int y, mo, d, h, mi, sec;
  if (!digits(s, 0, 4, y) || s.size() < 20 || s[4] != '-' || !digits(s, 5, 2, mo) || s[7] != '-' ||
      !digits(s, 8, 2, d) || (s[10] != 'T' && s[10] != 't') || !digits(s, 11, 2, h) ||
      s[13] != ':' || !digits(s, 14, 2, mi) || s[16] != ':' || !digits(s, 17, 2, sec)) {
    return refuse(kNotIso);
  }
  static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (mo < 1 || mo > 12 || d < 1) return refuse(kNotIso + ": no such date");
  const int mdays = kDays[mo - 1] + (mo == 2 && is_leap_year(y) ? 1 : 0);
  if (d > mdays || h > 23 || mi > 59 || sec > 60) return refuse(kNotIso + ": no such date or time");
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
    if (pos == start) return refuse(kNotIso);
    frac_us += static_cast<std::int64_t>(rounding);
  }
  if (pos + 1 != s.size() || (s[pos] != 'Z' && s[pos] != 'z')) return refuse(kNotIso);
  const std::int64_t day = days_from_civil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d));
  astro::UtcTime t;
  if (sec == 60) {
    // Only the last minute of a day that ends with a leap second has a second 60.
    if (h != 23 || mi != 59)
      return refuse("has second 60, which only the last minute (23:59) of a leap-second day has");
    if (!table.leap_second_at_end_of_day(day * 86400))
      return refuse("has second 60, but " + std::string(s.substr(0, 10)) +
                    " does not end with a leap second (leap-second table)");
    t.leap_second = true;
    t.t_utc_us = (day * 86400 + 86399) * 1000000LL + frac_us;
  } else {
    t.t_utc_us = (day * 86400 + h * 3600 + mi * 60 + sec) * 1000000LL + frac_us;
  }
  if (frac_us >= 1000000) return refuse(kNotIso + ": the fraction rounds up to a whole second");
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

bool parse_star(const json& js, const std::string& p, FieldReader& in, StarRecord& star) {
  if (!js.is_object()) return in.fail(p, p + " must be an object");
  if (!in.known_keys(js, p)) return false;
  double v[3];
  bool present = false;
  if (!in.numbers(js, p, "v", v, present)) return false;
  if (!present) return in.fail(p + ".v", p + ".v is missing");
  const Vec3 vv(v[0], v[1], v[2]);
  const double norm = vv.norm();
  if (!(norm > 0.5 && norm < 1.5)) return in.fail(p + ".v", p + ".v must be a unit vector");
  star.v_s = vv / norm;
  std::optional<std::int64_t> id;
  if (!in.integer(js, p, "id", id)) return false;
  if (id) star.id = static_cast<std::uint32_t>(*id);
  if (!in.number(js, p, "ra", star.ra_deg) || !in.number(js, p, "dec", star.dec_deg) ||
      !in.number(js, p, "pmra", star.pmra_mas_per_yr) ||
      !in.number(js, p, "pmdec", star.pmdec_mas_per_yr) || !in.number(js, p, "plx", star.plx_mas) ||
      !in.number(js, p, "mag", star.mag))
    return false;
  if (star.ra_deg.has_value() != star.dec_deg.has_value())
    return in.fail(p + ".ra", p + ".ra and dec must be given together");
  return true;
}

// The frame time, refused outside the span where the leap-second table gives TAI - UTC.
bool parse_time(const json& root, const astro::LeapSecondTable& table, ObservationFrame& f,
                FieldReader& in) {
  const auto t = root.find("t");
  if (t == root.end() || !t->is_string()) return in.fail("t", "t (ISO 8601 UTC string) is missing");
  f.t = t->get<std::string>();
  std::string why;
  if (!parse_iso8601_utc(f.t, f.utc, table, &why)) return in.fail("t", "t \"" + f.t + "\" " + why);
  const std::string span = time_span_error(f.utc, table);
  if (!span.empty()) return in.fail("t", "t \"" + f.t + "\" " + span);
  return true;
}

bool parse_incl(const json& incl, FieldReader& in, InclRecord& r) {
  std::optional<double> x, y;
  if (!in.number(incl, "incl", "x_deg", x) || !in.number(incl, "incl", "y_deg", y) ||
      !in.number(incl, "incl", "temp_c", r.temp_c))
    return false;
  if (!x || !y) return in.fail("incl", "incl needs x_deg and y_deg");
  r.x_deg = *x;
  r.y_deg = *y;
  return true;
}

bool parse_frame(const json& root, const astro::LeapSecondTable& table, FieldReader& in,
                 ObservationFrame& f) {
  if (!root.is_object()) return in.fail("", "a frame must be a JSON object");
  if (!in.known_keys(root, "") || !parse_time(root, table, f, in)) return false;
  const json* stars = nullptr;
  if (!in.array(root, "", "stars", stars)) return false;
  if (!stars) return in.fail("stars", "stars (array) is missing");
  f.stars.resize(stars->size());
  for (std::size_t i = 0; i < stars->size(); ++i) {
    if (!parse_star((*stars)[i], "stars[" + std::to_string(i) + "]", in, f.stars[i])) return false;
  }
  const json* incl = nullptr;
  if (!in.object(root, "", "incl", incl)) return false;
  if (incl) {
    InclRecord r;
    if (!parse_incl(*incl, in, r)) return false;
    f.incl = r;
  }
  double q[4];
  bool present = false;
  if (!in.numbers(root, "", "q_si", q, present)) return false;
  if (present) {
    const Quat qq(q[0], q[1], q[2], q[3]);
    if (!(qq.norm() > 0.5 && qq.norm() < 1.5))
      return in.fail("q_si", "q_si must be a unit quaternion (scalar first)");
    f.q_si = qq.normalized();
  }
  std::optional<std::int64_t> orientation;
  if (!in.integer(root, "", "orientation", orientation)) return false;
  if (orientation) f.orientation = static_cast<std::int32_t>(*orientation);
  return true;
}

}  // namespace

std::string time_span_error(const astro::UtcTime& t, const astro::LeapSecondTable& table) {
  constexpr std::int64_t kTableStartUs = 63072000LL * 1000000LL;  // 1972-01-01T00:00:00Z
  if (t.t_utc_us < kTableStartUs)
    return "is before 1972-01-01, where the leap-second table (TAI - UTC) starts";
  const std::int64_t expires_us = table.expires_utc_s() * 1000000LL;
  if (table.expires_utc_s() > 0 && t.t_utc_us > expires_us) {
    astro::UtcTime e;
    e.t_utc_us = expires_us;
    return "is after " + format_iso8601_utc(e).substr(0, 10) +
           ", when the leap-second table expires (TAI - UTC unknown; give a current table "
           "with --leap-seconds, e.g. /usr/share/zoneinfo/leap-seconds.list)";
  }
  return "";
}

LogLineResult parse_observation_line(std::string_view line, int line_number,
                                     const astro::LeapSecondTable& table) {
  LogLineResult r;
  json root;
  if (line.size() > kMaxLogLineBytes) {
    r.error = "line " + std::to_string(line_number) + ": longer than " +
              std::to_string(kMaxLogLineBytes) + " bytes";
    return r;
  }
  if (const JsonParseResult p = parse_json_checked(line, root, nullptr, line_number); !p.ok) {
    r.error = p.error;
    return r;
  }
  if (root.is_object()) {
    const auto t = root.find("t");
    if (t != root.end() && t->is_string()) r.t = t->get<std::string>();
  }
  ObservationFrame f;
  f.line = line_number;
  FieldReader in(InputFile::kLog);
  if (!parse_frame(root, table, in, f)) {
    r.error = "line " + std::to_string(line_number) + ": " + in.error();
    return r;
  }
  for (const std::string& w : in.warnings())
    r.warnings.push_back("line " + std::to_string(line_number) + ": " + w);
  r.frame = std::move(f);
  return r;
}

namespace {

// std::getline with a bound: a longer line is read to its end but only kMaxLogLineBytes + 1 of it
// kept (enough to refuse it), so a hostile line cannot claim unbounded memory.
bool read_bounded_line(std::istream& in, std::string& line) {
  line.clear();
  std::streambuf* sb = in.rdbuf();
  if (!in.good() || !sb) return false;
  bool any = false;
  for (int c = sb->sbumpc(); c != std::char_traits<char>::eof(); c = sb->sbumpc()) {
    any = true;
    if (c == '\n') return true;
    if (line.size() <= kMaxLogLineBytes) line.push_back(static_cast<char>(c));
  }
  in.setstate(std::ios::eofbit);
  return any;
}

}  // namespace

bool ObservationLogReader::next(LogLineResult& out) {
  std::string line;
  while (read_bounded_line(in_, line)) {
    ++line_;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    out = parse_observation_line(line, line_, table_);
    if (!out.frame) ++malformed_;
    return true;
  }
  return false;
}

}  // namespace dss::host
