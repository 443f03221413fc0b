// The hand formatter against glibc's snprintf("%.*f"), digit for digit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "protocol/nmea_format.hpp"

using namespace dss::protocol::nmea;

namespace {

std::string ours(double x, int decimals) {
  char buf[64];
  TextWriter w(buf, sizeof buf);
  if (!put_fixed(w, x, decimals)) return "(refused)";
  return std::string(buf, w.size());
}

std::string libc(double x, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}

}  // namespace

TEST(NmeaFormat, MatchesSnprintfOnEdgeCases) {
  const double cases[] = {0.0,        -0.0,         1.0,          -1.0,         0.5,
                          1.5,        2.5,          -2.5,         0.125,        0.375,
                          59.9999995, 59.99999995,  59.999999949, 9.9999999995, 99.995,
                          0.0049999,  -0.0001,      1e-12,        -1e-12,       123456.7890123,
                          5399.9999999, 10799.99999995, 1.005,    2.675,        1e8 + 0.5};
  for (double x : cases)
    for (int d = 0; d <= 9; ++d) {
      if (std::fabs(x) * std::pow(10.0, d) >= 4.5e15) continue;
      EXPECT_EQ(ours(x, d), libc(x, d)) << "x = " << x << ", decimals " << d;
    }
}

TEST(NmeaFormat, MatchesSnprintfOnRandomValues) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> mant(-1.0, 1.0);
  std::uniform_int_distribution<int> exp10(-8, 8), dec(0, 9);
  for (int i = 0; i < 200000; ++i) {
    const int d = dec(rng);
    const double x = mant(rng) * std::pow(10.0, exp10(rng));
    if (std::fabs(x) * std::pow(10.0, d) >= 4.5e15) continue;
    ASSERT_EQ(ours(x, d), libc(x, d)) << "x = " << x << ", decimals " << d;
  }
}

TEST(NmeaFormat, MatchesSnprintfOnExactTies) {
  // k + 0.5 scaled back: exact binary ties only when 10^-d * (k + 0.5) is representable, so
  // also the neighbouring doubles, where the exact value decides.
  for (int d = 0; d <= 3; ++d)
    for (int k = 0; k < 2000; ++k) {
      const double x = (k + 0.5) / std::pow(10.0, d);
      for (double y : {x, std::nextafter(x, 0.0), std::nextafter(x, 1e9)})
        ASSERT_EQ(ours(y, d), libc(y, d)) << "x = " << y << ", decimals " << d;
    }
}

TEST(NmeaFormat, RefusesWhatItCannotFormatExactly) {
  EXPECT_EQ(ours(std::numeric_limits<double>::quiet_NaN(), 3), "(refused)");
  EXPECT_EQ(ours(std::numeric_limits<double>::infinity(), 3), "(refused)");
  EXPECT_EQ(ours(1e13, 7), "(refused)");
  EXPECT_EQ(ours(1.0, 10), "(refused)");
}

TEST(NmeaFormat, UnsignedWithLeadingZeros) {
  char buf[32];
  TextWriter w(buf, sizeof buf);
  put_uint(w, 7, 3);
  put_uint(w, 0, 2);
  put_uint(w, 12345, 2);
  EXPECT_EQ(std::string(buf, w.size()), "0070012345");
}

TEST(NmeaFormat, WriterFailsPastItsEnd) {
  char buf[4];
  TextWriter w(buf, sizeof buf);
  w.put("abcde");
  EXPECT_FALSE(w.ok());
  EXPECT_EQ(w.size(), 4u);
}
