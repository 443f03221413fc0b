#include "tufftilt/d801_parser.hpp"

#include <algorithm>
#include <cstring>

#include "core/dss_assert.hpp"

namespace dss::tufftilt {

namespace {

constexpr double kPow10[16] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                               1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};

struct Field {
  const char* p;
  std::size_t n;
  bool is(const char* lit) const { return std::strlen(lit) == n && std::memcmp(p, lit, n) == 0; }
};

// Splits s[0..n) at commas into at most kMaxFields fields; returns the count, or 0 on too many.
constexpr std::size_t kMaxFields = 16;
std::size_t split(const char* s, std::size_t n, std::array<Field, kMaxFields>& f) {
  std::size_t count = 0, start = 0;
  for (std::size_t i = 0; i <= n; ++i) {
    if (i == n || s[i] == ',') {
      if (count == kMaxFields) return 0;
      f[count++] = {s + start, i - start};
      start = i + 1;
    }
  }
  return count;
}

bool starts_with(const char* s, std::size_t n, const char* prefix) {
  const std::size_t k = std::strlen(prefix);
  return n >= k && std::memcmp(s, prefix, k) == 0;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool valid_serial(const Field& f) {
  if (f.n == 0 || f.n > wire::kMaxSerial) return false;
  return std::all_of(f.p, f.p + f.n, [](char c) {
    return (c >= '0' && c <= '9') || (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '-';
  });
}

// A degree or temperature field as the unit prints it: "%07.3f" (d801_wire.hpp). The fixed shape
// makes a dropped digit a format error: the XOR checksum misses two dropped equal characters.
bool fixed_decimal(const Field& f, double& out) {
  if (f.n != wire::kFixedFieldChars || f.p[f.n - 1 - wire::kFixedFieldDecimals] != '.') return false;
  return parse_decimal(f.p, f.n, out);
}

// An angle field with its unit letter (D degrees, M microradians).
bool angle_deg(const Field& value, const Field& unit, double& out) {
  double v = 0.0;
  if (unit.is("D")) return fixed_decimal(value, out);
  if (!parse_decimal(value.p, value.n, v)) return false;
  if (unit.is("M")) {
    out = v * wire::kDegPerMicroradian;
    return true;
  }
  return false;
}

}  // namespace

std::uint8_t nmea_checksum(const char* s, std::size_t n) {
  std::uint8_t x = 0;
  for (std::size_t i = 0; i < n; ++i) x = static_cast<std::uint8_t>(x ^ static_cast<std::uint8_t>(s[i]));
  return x;
}

bool parse_decimal(const char* s, std::size_t n, double& out) {
  std::size_t i = 0;
  bool neg = false;
  if (i < n && (s[i] == '+' || s[i] == '-')) neg = s[i++] == '-';
  std::uint64_t mant = 0;
  int digits = 0, frac = 0;
  bool dot = false;
  for (; i < n; ++i) {
    const char c = s[i];
    if (c == '.') {
      if (dot) return false;
      dot = true;
      continue;
    }
    if (c < '0' || c > '9') return false;
    if (++digits > 15) return false;
    mant = mant * 10u + static_cast<std::uint64_t>(c - '0');
    if (dot) ++frac;
  }
  if (digits == 0) return false;
  const double v = static_cast<double>(mant) / kPow10[frac];  // both exact: one rounding
  out = neg ? -v : v;
  return true;
}

std::size_t format_command(const char* target, const char* source, const char* cmd, char* out,
                           std::size_t cap) {
  const std::size_t lt = std::strlen(target), ls = std::strlen(source), lc = std::strlen(cmd);
  const std::size_t n = 1 + lt + ls + lc + 2;
  if (n + 1 > cap) return 0;
  char* p = out;
  *p++ = wire::kCommandStart;
  std::memcpy(p, target, lt), p += lt;
  std::memcpy(p, source, ls), p += ls;
  std::memcpy(p, cmd, lc), p += lc;
  *p++ = '\r';
  *p++ = '\n';
  *p = '\0';
  return n;
}

D801Event D801Parser::accept(double x, double y, double t, D801Format f, const char* sn,
                             std::size_t sn_len) {
  if (!(x >= -wire::kRangeDeg && x <= wire::kRangeDeg && y >= -wire::kRangeDeg &&
        y <= wire::kRangeDeg && t >= wire::kMinTempC && t <= wire::kMaxTempC)) {
    ++counters_.out_of_range;
    return D801Event::kOutOfRange;
  }
  reading_.x_deg = x;
  reading_.y_deg = y;
  reading_.temp_c = t;
  reading_.format = f;
  std::memcpy(reading_.serial.data(), sn, sn_len);
  reading_.serial[sn_len] = '\0';
  ++counters_.readings;
  return D801Event::kReading;
}

D801Event D801Parser::parse_sim(const char* s, std::size_t n) {
  std::array<Field, kMaxFields> f{};
  double x = 0, y = 0, t = 0;
  if (split(s + 1, n - 1, f) != 4 || !fixed_decimal(f[0], x) || !fixed_decimal(f[1], y) ||
      !fixed_decimal(f[2], t) || !valid_serial(f[3])) {
    ++counters_.format_errors;
    return D801Event::kFormatError;
  }
  return accept(x, y, t, D801Format::kSim, f[3].p, f[3].n);
}

D801Event D801Parser::parse_xdr(const char* s, std::size_t n) {
  if (n < 4 || s[n - 3] != '*' || hex_value(s[n - 2]) < 0 || hex_value(s[n - 1]) < 0) {
    ++counters_.format_errors;
    return D801Event::kFormatError;
  }
  const int want = hex_value(s[n - 2]) * 16 + hex_value(s[n - 1]);
  if (nmea_checksum(s + 1, n - 4) != want) {
    ++counters_.checksum_errors;
    return D801Event::kChecksumError;
  }
  std::array<Field, kMaxFields> f{};
  double x = 0, y = 0, t = 0;
  const std::size_t nf = split(s + 1, n - 4, f);
  if (nf != 13 || !f[0].is("YXXDR") || !f[1].is("A") || !f[4].is("N") || !f[5].is("A") ||
      !f[8].is("E") || !f[9].is("C") || !f[11].is("C") || f[12].n < 3 || f[12].p[0] != 'T' ||
      f[12].p[1] != '-' || !angle_deg(f[2], f[3], y) || !angle_deg(f[6], f[7], x) ||
      !fixed_decimal(f[10], t) || !valid_serial({f[12].p + 2, f[12].n - 2})) {
    ++counters_.format_errors;
    return D801Event::kFormatError;
  }
  return accept(x, y, t, D801Format::kXdr, f[12].p + 2, f[12].n - 2);
}

D801Event D801Parser::parse_line(const char* s, std::size_t n) {
  if (n == 0) return D801Event::kNone;
  ++counters_.lines;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c > 0x7E) {
      ++counters_.garbage_lines;
      return D801Event::kGarbage;
    }
  }
  if (starts_with(s, n, wire::kXdrTalker)) return parse_xdr(s, n);
  if (s[0] == wire::kReplyStart) return parse_sim(s, n);
  if (starts_with(s, n, wire::kErrorPrefix)) {
    const std::size_t k = std::min(n, error_text_.size() - 1);
    std::memcpy(error_text_.data(), s, k);
    error_text_[k] = '\0';
    ++counters_.error_replies;
    return D801Event::kErrorReply;
  }
  if (s[0] == wire::kCommandStart) {
    ++counters_.echoes;
    return D801Event::kEcho;
  }
  ++counters_.garbage_lines;
  return D801Event::kGarbage;
}

D801Event D801Parser::push(std::uint8_t byte) {
  ++counters_.bytes;
  if (state_ == State::kDiscard) {
    if (byte == '\n') state_ = State::kLine;
    return D801Event::kNone;
  }
  if (byte == '\n') {
    const std::size_t n = len_;
    len_ = 0;
    return parse_line(line_.data(), n);
  }
  if (byte == '\r') return D801Event::kNone;
  if (byte == static_cast<std::uint8_t>(wire::kReplyStart) && len_ > 0) {
    // '$' only ever starts a reply: whatever came before it on this line was noise.
    len_ = 0;
    ++counters_.lines;
    ++counters_.garbage_lines;
    line_[len_++] = static_cast<char>(byte);
    return D801Event::kGarbage;
  }
  if (len_ == line_.size()) {
    len_ = 0;
    state_ = State::kDiscard;
    ++counters_.overlong;
    return D801Event::kOverlong;
  }
  DSS_ASSERT(len_ < line_.size(), len_);
  line_[len_++] = static_cast<char>(byte);
  return D801Event::kNone;
}

}  // namespace dss::tufftilt
