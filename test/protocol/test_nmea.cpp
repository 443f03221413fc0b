// NMEA sentences from FIX messages: published checksums, exact sentences (checksums computed
// outside this code base), positions against snprintf to the last digit, round trips.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "protocol/nmea.hpp"

using namespace dss::protocol;
using namespace dss::protocol::nmea;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRad = kPi / 180.0;

FixMessage valid_fix() {
  FixMessage m;
  m.t_utc_us = 1622520720250000;  // 2021-06-01T04:12:00.250Z
  m.lat_rad = (48.0 + 7.038 / 60.0) * kRad;
  m.lon_rad = (11.0 + 31.0 / 60.0) * kRad;
  m.cov_nn_m2 = 30000.1f;
  m.cov_ne_m2 = 120.2f;
  m.cov_ee_m2 = 15000.3f;
  m.sigma_geo_m = 212.4f;
  m.rms_residual_arcsec = 6.1f;
  m.n_stars = 10;
  m.n_frames = 1;
  m.flags = kFixValid;
  return m;
}

std::string sentence(Sentence s, const FixMessage& m, const char* talker = "GP") {
  char buf[kMaxSentenceChars];
  const std::size_t n = encode_sentence(s, m, talker, buf, sizeof buf);
  return std::string(buf, n);
}

std::vector<std::string> fields_of(const std::string& s) {
  std::vector<std::string> f;
  const std::string body = s.substr(1, s.find('*') - 1);
  std::size_t a = 0;
  for (;;) {
    const std::size_t b = body.find(',', a);
    f.push_back(body.substr(a, b - a));
    if (b == std::string::npos) return f;
    a = b + 1;
  }
}

bool checksum_ok(const std::string& s) {
  const std::size_t star = s.find('*');
  if (s[0] != '$' || star == std::string::npos || s.size() != star + 5) return false;
  char hex[3];
  std::snprintf(hex, sizeof hex, "%02X", checksum(s.data() + 1, star - 1));
  return s.compare(star + 1, 2, hex) == 0 && s.compare(star + 3, 2, "\r\n") == 0;
}

// "ddmm.mmmmmmm" (or dddmm) to units of 1e-7 arc-minutes, exactly, from the digits.
long long angle_units(const std::string& f) {
  const std::size_t dot = f.find('.');
  const long long deg = std::stoll(f.substr(0, dot - 2));
  const long long min = std::stoll(f.substr(dot - 2, 2));
  const long long frac = std::stoll(f.substr(dot + 1));
  EXPECT_EQ(f.size() - dot - 1, 7u);
  return (deg * 60 + min) * 10000000LL + frac;
}

// The same from snprintf("%.7f") of the arc-minutes.
long long snprintf_units(double deg) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.7f", std::fabs(deg) * 60.0);
  const std::string s = buf;
  const std::size_t dot = s.find('.');
  return std::stoll(s.substr(0, dot)) * 10000000LL + std::stoll(s.substr(dot + 1));
}

}  // namespace

TEST(Nmea, ChecksumOfPublishedSentences) {
  // Examples as published (NMEA references, receiver manuals) with their checksums.
  const char* published[] = {
      "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n",
      "$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A\r\n",
      "$GPGST,172814.0,0.006,0.023,0.020,273.6,0.023,0.020,0.031*6A\r\n",
      "$GPZDA,201530.00,04,07,2002,00,00*60\r\n",
      "$GPGGA,092750.000,5321.6802,N,00630.3372,W,1,8,1.03,61.7,M,55.2,M,,*76\r\n"};
  for (const char* p : published) EXPECT_TRUE(checksum_ok(p)) << p;
}

TEST(Nmea, ExactSentencesOfAValidFix) {
  const FixMessage m = valid_fix();
  EXPECT_EQ(sentence(Sentence::kGga, m), "$GPGGA,041200.25,4807.0380000,N,01131.0000000,E,1,10,22.36,,M,,M,,*5A\r\n");
  EXPECT_EQ(sentence(Sentence::kRmc, m), "$GPRMC,041200.25,A,4807.0380000,N,01131.0000000,E,,,010621,,,A*58\r\n");
  EXPECT_EQ(sentence(Sentence::kZda, m), "$GPZDA,041200.25,01,06,2021,00,00*60\r\n");
}

TEST(Nmea, NoFixReportsNoPosition) {
  FixMessage m = valid_fix();
  for (std::uint16_t flags : {std::uint16_t{0}, std::uint16_t(kFixValid | kFixStale),
                              std::uint16_t(kFixValid | kFixMoving), std::uint16_t(kFixStale)}) {
    m.flags = flags;
    EXPECT_EQ(sentence(Sentence::kGga, m), "$GPGGA,041200.25,,,,,0,00,,,M,,M,,*48\r\n");
    EXPECT_EQ(sentence(Sentence::kRmc, m), "$GPRMC,041200.25,V,,,,,,,010621,,,N*79\r\n");
    EXPECT_EQ(sentence(Sentence::kGst, m), "$GPGST,041200.25,,,,,,,*79\r\n");
  }
  m = valid_fix();
  m.lat_rad = std::nan("");
  EXPECT_EQ(sentence(Sentence::kGga, m), "$GPGGA,041200.25,,,,,0,00,,,M,,M,,*48\r\n");
  m = valid_fix();
  m.t_utc_us = 0;  // time not set: empty time and date
  m.flags = 0;
  EXPECT_EQ(sentence(Sentence::kGga, m), "$GPGGA,,,,,,0,00,,,M,,M,,*66\r\n");
  EXPECT_EQ(sentence(Sentence::kZda, m), "$GPZDA,,,,,,*48\r\n");
}

TEST(Nmea, TimeRoundsToTheCentisecondAcrossTheYear) {
  FixMessage m = valid_fix();
  m.t_utc_us = 1640995199996000;  // 2021-12-31T23:59:59.996Z
  EXPECT_EQ(sentence(Sentence::kZda, m, "GN"), "$GNZDA,000000.00,01,01,2022,00,00*7A\r\n");
  m.t_utc_us = 951782400000000 - 1;  // 2000-02-29T00:00:00Z less 1 us: leap day
  EXPECT_EQ(fields_of(sentence(Sentence::kZda, m))[2], "29");
}

TEST(Nmea, PositionDigitsAgreeWithSnprintf) {
  std::mt19937_64 rng(10);
  std::uniform_real_distribution<double> lat(-kPi / 2, kPi / 2), lon(-kPi, kPi);
  FixMessage m = valid_fix();
  for (int i = 0; i < 20000; ++i) {
    m.lat_rad = lat(rng);
    m.lon_rad = lon(rng);
    const auto f = fields_of(sentence(Sentence::kGga, m));
    const double lat_deg = m.lat_rad * (180.0 / 3.14159265358979323846);
    const double lon_deg = m.lon_rad * (180.0 / 3.14159265358979323846);
    ASSERT_EQ(angle_units(f[2]), snprintf_units(lat_deg)) << f[2];
    ASSERT_EQ(angle_units(f[4]), snprintf_units(lon_deg)) << f[4];
    ASSERT_EQ(f[3], lat_deg < 0 ? "S" : "N");
    ASSERT_EQ(f[5], lon_deg < 0 ? "W" : "E");
    ASSERT_EQ(f[2].find('.'), 4u);
    ASSERT_EQ(f[4].find('.'), 5u);
  }
}

TEST(Nmea, RoundingCarriesIntoTheDegrees) {
  FixMessage m = valid_fix();
  m.lat_rad = (48.0 + 59.99999996 / 60.0) * kRad;
  m.lon_rad = -(179.0 + 59.99999997 / 60.0) * kRad;
  auto f = fields_of(sentence(Sentence::kGga, m));
  EXPECT_EQ(f[2], "4900.0000000");
  EXPECT_EQ(f[4], "18000.0000000");
  EXPECT_EQ(f[5], "W");
  m.lat_rad = 0.0;
  m.lon_rad = kPi;  // the antimeridian
  f = fields_of(sentence(Sentence::kGga, m));
  EXPECT_EQ(f[2] + f[3], "0000.0000000N");
  EXPECT_EQ(f[4] + f[5], "18000.0000000E");
  m.lat_rad = -1e-15;  // rounds to zero: no southern zero
  m.lon_rad = -kPi;
  f = fields_of(sentence(Sentence::kGga, m));
  EXPECT_EQ(f[2] + f[3], "0000.0000000N");
  EXPECT_EQ(f[4] + f[5], "18000.0000000W");
  m.lon_rad = kPi + 1e-9;  // just past the antimeridian: wrapped west
  f = fields_of(sentence(Sentence::kGga, m));
  EXPECT_EQ(f[5], "W");
  m.lat_rad = -kPi / 2;
  f = fields_of(sentence(Sentence::kGga, m));
  EXPECT_EQ(f[2] + f[3], "9000.0000000S");
}

TEST(Nmea, GstCarriesTheCovariance) {
  const FixMessage m = valid_fix();
  const auto f = fields_of(sentence(Sentence::kGst, m));
  ASSERT_EQ(f.size(), 9u);
  EXPECT_EQ(f[0], "GPGST");
  EXPECT_EQ(f[1], "041200.25");
  const double major = std::stod(f[3]), minor = std::stod(f[4]), orient = std::stod(f[5]);
  EXPECT_NEAR(std::stod(f[6]), std::sqrt(30000.1), 5e-4);
  EXPECT_NEAR(std::stod(f[7]), std::sqrt(15000.3), 5e-4);
  EXPECT_EQ(f[8], "");
  // The ellipse is the covariance's eigen-decomposition: C v = major^2 v with v the north/east
  // unit vector at `orient` degrees from north (to the 0.05 deg the field is rounded to).
  const double th = orient * kRad, vn = std::cos(th), ve = std::sin(th);
  const double nn = m.cov_nn_m2, ne = m.cov_ne_m2, ee = m.cov_ee_m2;
  const double tol = (nn - ee) * 0.05 * kRad;
  EXPECT_NEAR(nn * vn + ne * ve, major * major * vn, tol);
  EXPECT_NEAR(ne * vn + ee * ve, major * major * ve, tol);
  EXPECT_GT(orient, 0.0);  // a positive north-east correlation tilts the major axis east of north
  EXPECT_LT(orient, 1.0);
  EXPECT_NEAR(major * major + minor * minor, nn + ee, 0.1);
  EXPECT_NEAR(major * major * minor * minor, nn * ee - ne * ne, 1e-5 * nn * ee);
  // 6.1" of star residual as ground arc at 48 deg (mean radius 6 378 km): 188.6 m.
  EXPECT_NEAR(std::stod(f[2]), 6.1 * kPi / 648000.0 * 6.3775e6, 0.5);
  // The major axis along east when east is the larger variance.
  FixMessage e = m;
  e.cov_nn_m2 = 100.0f;
  e.cov_ee_m2 = 400.0f;
  e.cov_ne_m2 = 0.0f;
  const auto g = fields_of(sentence(Sentence::kGst, e));
  EXPECT_EQ(g[3] + " " + g[4] + " " + g[5], "20.000 10.000 90.0");
}

TEST(Nmea, EverySentenceFitsItsLimitAndParsesBack) {
  FixMessage m = valid_fix();
  m.lat_rad = -89.99 * kRad;
  m.lon_rad = -179.99 * kRad;
  m.n_stars = 200;
  m.cov_nn_m2 = 3e13f;
  m.cov_ee_m2 = 2.5e13f;
  m.sigma_geo_m = 7e6f;
  m.rms_residual_arcsec = 3000.0f;
  for (Sentence s : kSentenceOrder) {
    const std::string t = sentence(s, m, "GN");
    ASSERT_FALSE(t.empty());
    EXPECT_LE(t.size(), kMaxSentenceChars) << t;
    EXPECT_TRUE(checksum_ok(t)) << t;
  }
  const auto f = fields_of(sentence(Sentence::kGga, m));
  EXPECT_EQ(f[7], "99");    // satellites: two digits
  EXPECT_EQ(f[8], "99.99");  // HDOP clamped
  // Round trip of an ordinary fix: decimal degrees within 1e-7' of the FIX.
  m = valid_fix();
  m.lat_rad = -33.856784 * kRad;
  m.lon_rad = 151.215297 * kRad;
  const auto r = fields_of(sentence(Sentence::kRmc, m));
  const double lat = (std::stod(r[3].substr(0, 2)) + std::stod(r[3].substr(2)) / 60.0) * (r[4] == "S" ? -1 : 1);
  const double lon = (std::stod(r[5].substr(0, 3)) + std::stod(r[5].substr(3)) / 60.0) * (r[6] == "W" ? -1 : 1);
  EXPECT_NEAR(lat, -33.856784, 1e-7 / 60.0 + 1e-12);
  EXPECT_NEAR(lon, 151.215297, 1e-7 / 60.0 + 1e-12);
}

TEST(Nmea, SettingsChooseSentencesInOrderAndTalker) {
  NmeaSettings s;
  s.talker[0] = 'G';
  s.talker[1] = 'N';
  std::vector<std::string> got;
  const int n = for_each_sentence(valid_fix(), s, [&](const char* t, std::size_t k) { got.emplace_back(t, k); });
  ASSERT_EQ(n, 4);
  EXPECT_EQ(got[0].substr(0, 6), "$GNRMC");
  EXPECT_EQ(got[1].substr(0, 6), "$GNGGA");
  EXPECT_EQ(got[2].substr(0, 6), "$GNGST");
  EXPECT_EQ(got[3].substr(0, 6), "$GNZDA");
  s.sentences = mask_of(Sentence::kGga) | mask_of(Sentence::kZda);
  got.clear();
  EXPECT_EQ(for_each_sentence(valid_fix(), s, [&](const char* t, std::size_t k) { got.emplace_back(t, k); }), 2);
  EXPECT_EQ(got[0].substr(3, 3) + got[1].substr(3, 3), "GGAZDA");
}

TEST(Nmea, HdopRule) {
  EXPECT_DOUBLE_EQ(hdop_from_sigma_geo(95.0), 10.0);
  EXPECT_DOUBLE_EQ(hdop_from_sigma_geo(0.0), 0.01);
  EXPECT_DOUBLE_EQ(hdop_from_sigma_geo(1e9), 99.99);
}
