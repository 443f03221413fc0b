#include "protocol/nmea_format.hpp"

#include <cmath>

namespace dss::protocol::nmea {

namespace {

constexpr double kPow10[10] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
constexpr double kTwo52 = 4503599627370496.0;

}  // namespace

bool scaled_round(double x, int decimals, std::int64_t& out) {
  if (decimals < 0 || decimals > 9 || !std::isfinite(x)) return false;
  const double s = kPow10[decimals];  // exact in binary64
  const double p = x * s;
  if (!(std::fabs(p) < kTwo52)) return false;
  // x * s = p + e exactly (fma gives the rounding error of the product).
  const double e = std::fma(x, s, -p);
  double r = std::nearbyint(p);  // half to even on p
  const double t = p - r;        // exact: |t| <= 0.5 and a multiple of ulp(p)
  // |t| < 0.5 leaves |t + e| < 0.5 (|e| <= ulp(p)/2); only a tie on p depends on e's sign.
  if (t == 0.5 && e > 0.0) r += 1.0;
  if (t == -0.5 && e < 0.0) r -= 1.0;
  out = static_cast<std::int64_t>(r);
  return true;
}

void put_uint(TextWriter& w, std::uint64_t value, int width) {
  char digits[20];
  int n = 0;
  while (value > 0xFFFFFFFFu) {  // 64-bit division is a library call on a 32-bit core
    digits[n++] = static_cast<char>('0' + value % 10u);
    value /= 10u;
  }
  auto v = static_cast<std::uint32_t>(value);
  do {
    digits[n++] = static_cast<char>('0' + v % 10u);
    v /= 10u;
  } while (v != 0u);
  for (int i = n; i < width; ++i) w.put('0');
  while (n > 0) w.put(digits[--n]);
}

bool put_fixed(TextWriter& w, double x, int decimals) {
  std::int64_t v = 0;
  if (!scaled_round(x, decimals, v)) return false;
  if (std::signbit(x)) w.put('-');
  const std::uint64_t a = static_cast<std::uint64_t>(v < 0 ? -v : v);
  const std::uint64_t unit = static_cast<std::uint64_t>(kPow10[decimals]);
  put_uint(w, a / unit);
  if (decimals > 0) {
    w.put('.');
    put_uint(w, a % unit, decimals);
  }
  return true;
}

}  // namespace dss::protocol::nmea
