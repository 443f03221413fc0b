#include "protocol/nmea.hpp"

#include <cmath>

#include "core/geodesy.hpp"
#include "protocol/commands.hpp"
#include "protocol/nmea_format.hpp"

namespace dss::protocol::nmea {

namespace {

// UTC of a fix, rounded to the centisecond the sentences carry.
struct UtcFields {
  bool known = false;
  int year = 0, month = 0, day = 0, hour = 0, minute = 0, second = 0, centi = 0;
};

// Proleptic Gregorian date of a day count since 1970-01-01 (days_from_civil's inverse).
// Days 2000 ... 2100 only (utc_fields checks), so 32-bit arithmetic.
void civil_from_days(std::int32_t z, int& y, int& m, int& d) {
  z += 719468;
  const std::int32_t era = z / 146097;
  const std::int32_t doe = z - era * 146097;
  const std::int32_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const std::int32_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const std::int32_t mp = (5 * doy + 2) / 153;
  d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  y = static_cast<int>(yoe + era * 400 + (m <= 2 ? 1 : 0));
}

UtcFields utc_fields(std::int64_t t_utc_us) {
  UtcFields u;
  if (t_utc_us < kMinTimeUtcUs || t_utc_us >= kMaxTimeUtcUs) return u;  // time not set
  const std::int64_t cs = (t_utc_us + 5000) / 10000;  // 64-bit divisions once, then 32-bit
  const auto days = static_cast<std::int32_t>(cs / 8'640'000);
  auto rest = static_cast<std::int32_t>(cs - static_cast<std::int64_t>(days) * 8'640'000);
  civil_from_days(days, u.year, u.month, u.day);
  u.hour = static_cast<int>(rest / 360'000);
  rest %= 360'000;
  u.minute = static_cast<int>(rest / 6000);
  rest %= 6000;
  u.second = static_cast<int>(rest / 100);
  u.centi = static_cast<int>(rest % 100);
  u.known = true;
  return u;
}

void put_time(TextWriter& w, const UtcFields& u) {
  if (!u.known) return;
  put_uint(w, static_cast<std::uint64_t>(u.hour), 2);
  put_uint(w, static_cast<std::uint64_t>(u.minute), 2);
  put_uint(w, static_cast<std::uint64_t>(u.second), 2);
  w.put('.');
  put_uint(w, static_cast<std::uint64_t>(u.centi), 2);
}

// Degrees and minutes with 7 decimals (1e-7' = 0.19 mm), the hemisphere letter after a comma:
// "ddmm.mmmmmmm,N". The minutes are rounded as one integer, so 59.99999995' carries into the
// degrees. `deg_digits` is 2 for latitude, 3 for longitude.
void put_angle(TextWriter& w, double deg, int deg_digits, char positive, char negative) {
  std::int64_t units = 0;  // 1e-7 arc-minutes
  scaled_round(std::fabs(deg) * 60.0, 7, units);
  constexpr std::int64_t kPerDegree = 600'000'000;
  constexpr std::uint32_t kPerMinute = 10'000'000;
  const std::int64_t whole_deg = units / kPerDegree;  // the one 64-bit division
  const auto rest = static_cast<std::uint32_t>(units - whole_deg * kPerDegree);
  put_uint(w, static_cast<std::uint64_t>(whole_deg), deg_digits);
  put_uint(w, rest / kPerMinute, 2);
  w.put('.');
  put_uint(w, rest % kPerMinute, 7);
  w.put(',');
  w.put(deg < 0.0 && units != 0 ? negative : positive);
}

struct Position {
  bool known = false;
  double lat_deg = 0.0, lon_deg = 0.0;
};

Position position_of(const FixMessage& fix) {
  Position p;
  if (!reports_position(fix)) return p;
  p.lat_deg = fix.lat_rad * kDegPerRad;
  p.lon_deg = fix.lon_rad * kDegPerRad;
  if (p.lon_deg > 180.0) p.lon_deg -= 360.0;
  if (p.lon_deg < -180.0) p.lon_deg += 360.0;
  p.known = std::isfinite(p.lat_deg) && std::fabs(p.lat_deg) <= 90.0 && std::isfinite(p.lon_deg) &&
            std::fabs(p.lon_deg) <= 180.0;
  return p;
}

// "lat,N,lon,E" or the four empty fields ",,,".
void put_position(TextWriter& w, const Position& p) {
  if (!p.known) {
    w.put(",,,");
    return;
  }
  put_angle(w, p.lat_deg, 2, 'N', 'S');
  w.put(',');
  put_angle(w, p.lon_deg, 3, 'E', 'W');
}

// A length in metres: 3 decimals below 10 km, 1 below 1000 km, 0 above (at most 9 characters,
// so GST stays within 82 characters); empty when not finite or negative.
void put_metres(TextWriter& w, double m) {
  if (!std::isfinite(m) || m < 0.0) return;
  if (m > 9'999'999.0) m = 9'999'999.0;
  put_fixed(w, m, m < 1e4 ? 3 : m < 1e6 ? 1 : 0);
}

void put_gga_body(TextWriter& w, const FixMessage& fix) {
  const Position p = position_of(fix);
  put_time(w, utc_fields(fix.t_utc_us));
  w.put(',');
  put_position(w, p);
  w.put(p.known ? ",1," : ",0,");
  put_uint(w, p.known ? (fix.n_stars > 99 ? 99u : fix.n_stars) : 0u, 2);
  w.put(',');
  if (p.known) put_fixed(w, hdop_from_sigma_geo(fix.sigma_geo_m), 2);
  w.put(",,M,,M,,");  // no altitude: the sextant measures none (docs/nmea.md)
}

// The error ellipse of the 2x2 north/east covariance: semi-axes (1 sigma) and the orientation
// of the major axis in degrees from true north, clockwise, in [0, 180).
struct Ellipse {
  double major_m = 0.0, minor_m = 0.0, orient_deg = 0.0;
};

Ellipse ellipse_of(double nn, double ne, double ee) {
  const double mean = 0.5 * (nn + ee);
  const double half = 0.5 * (nn - ee);
  const double root = std::sqrt(half * half + ne * ne);
  Ellipse e;
  e.major_m = std::sqrt(std::fmax(0.0, mean + root));
  e.minor_m = std::sqrt(std::fmax(0.0, mean - root));
  double deg = 0.5 * std::atan2(2.0 * ne, nn - ee) * kDegPerRad;
  if (deg < 0.0) deg += 180.0;
  e.orient_deg = deg >= 180.0 ? deg - 180.0 : deg;
  return e;
}

void put_gst_body(TextWriter& w, const FixMessage& fix) {
  put_time(w, utc_fields(fix.t_utc_us));
  const bool known = position_of(fix).known;
  const double nn = fix.cov_nn_m2, ne = fix.cov_ne_m2, ee = fix.cov_ee_m2;
  if (!known || !std::isfinite(nn + ne + ee) || nn < 0.0 || ee < 0.0) {
    w.put(",,,,,,,");
    return;
  }
  // Star residual RMS as ground arc: the counterpart of a GNSS range residual.
  const double rms_m = static_cast<double>(fix.rms_residual_arcsec) * kRadPerArcsec * mean_radius_m(kWgs84, fix.lat_rad);
  const Ellipse el = ellipse_of(nn, ne, ee);
  w.put(',');
  put_metres(w, rms_m);
  w.put(',');
  put_metres(w, el.major_m);
  w.put(',');
  put_metres(w, el.minor_m);
  w.put(',');
  put_fixed(w, el.orient_deg, 1);
  w.put(',');
  put_metres(w, std::sqrt(nn));
  w.put(',');
  put_metres(w, std::sqrt(ee));
  w.put(',');  // no altitude sigma
}

void put_rmc_body(TextWriter& w, const FixMessage& fix) {
  const UtcFields u = utc_fields(fix.t_utc_us);
  const Position p = position_of(fix);
  put_time(w, u);
  w.put(p.known ? ",A," : ",V,");
  put_position(w, p);
  w.put(",,,");  // speed and course empty: the sextant measures no velocity
  if (u.known) {
    put_uint(w, static_cast<std::uint64_t>(u.day), 2);
    put_uint(w, static_cast<std::uint64_t>(u.month), 2);
    put_uint(w, static_cast<std::uint64_t>(u.year % 100), 2);
  }
  w.put(p.known ? ",,,A" : ",,,N");  // no magnetic variation; mode autonomous / not valid
}

void put_zda_body(TextWriter& w, const FixMessage& fix) {
  const UtcFields u = utc_fields(fix.t_utc_us);
  put_time(w, u);
  w.put(',');
  if (u.known) {
    put_uint(w, static_cast<std::uint64_t>(u.day), 2);
    w.put(',');
    put_uint(w, static_cast<std::uint64_t>(u.month), 2);
    w.put(',');
    put_uint(w, static_cast<std::uint64_t>(u.year), 4);
    w.put(",00,00");
  } else {
    w.put(",,,,");
  }
}

const char* name_of(Sentence s) {
  switch (s) {
    case Sentence::kGga: return "GGA";
    case Sentence::kGst: return "GST";
    case Sentence::kRmc: return "RMC";
    case Sentence::kZda: return "ZDA";
  }
  return "";
}

char hex_digit(unsigned v) { return static_cast<char>(v < 10 ? '0' + v : 'A' + (v - 10)); }

}  // namespace

std::uint8_t checksum(const char* body, std::size_t n) {
  unsigned sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum ^= static_cast<unsigned char>(body[i]);
  return static_cast<std::uint8_t>(sum);
}

bool reports_position(const FixMessage& fix) {
  return (fix.flags & kFixValid) && !(fix.flags & (kFixStale | kFixMoving));
}

double hdop_from_sigma_geo(double sigma_geo_m) {
  if (!std::isfinite(sigma_geo_m)) return 99.99;
  const double h = sigma_geo_m / kUereM;
  return h < 0.01 ? 0.01 : h > 99.99 ? 99.99 : h;
}

std::size_t encode_sentence(Sentence s, const FixMessage& fix, const char talker[2], char* out,
                            std::size_t capacity) {
  TextWriter w(out, capacity);
  w.put('$');
  w.put(talker[0]);
  w.put(talker[1]);
  w.put(name_of(s));
  w.put(',');
  switch (s) {
    case Sentence::kGga: put_gga_body(w, fix); break;
    case Sentence::kGst: put_gst_body(w, fix); break;
    case Sentence::kRmc: put_rmc_body(w, fix); break;
    case Sentence::kZda: put_zda_body(w, fix); break;
  }
  if (!w.ok()) return 0;
  const unsigned sum = checksum(out + 1, w.size() - 1);
  w.put('*');
  w.put(hex_digit(sum >> 4));
  w.put(hex_digit(sum & 0xFu));
  w.put("\r\n");
  return w.ok() ? w.size() : 0;
}

}  // namespace dss::protocol::nmea
