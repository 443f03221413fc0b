#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

#include "astro/leap_seconds_list.hpp"
#include "astro/time_scales.hpp"
#include "erfa_helpers.hpp"

using namespace dss;
using namespace dss::astro;

namespace {
double jd_diff_s(const JulianDate& a, double b1, double b2) {
  return ((a.jd1 - b1) + (a.jd2 - b2)) * 86400.0;
}
}  // namespace

TEST(TimeScales, TaiTtUt1MatchErfaForRandomInstants1972To2040) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> t_us(63072000LL * 1000000, 2208988800LL * 1000000);
  for (int k = 0; k < 2000; ++k) {
    const std::int64_t t = t_us(rng);
    double u1, u2, a1, a2, t1, t2, b1, b2;
    test::erfa_utc_from_posix_us(t, u1, u2);
    ASSERT_GE(eraUtctai(u1, u2, &a1, &a2), 0);  // 1 = "dubious year" (after the table)
    eraTaitt(a1, a2, &t1, &t2);
    eraUtcut1(u1, u2, -0.3, &b1, &b2);
    JulianDate tai, tt, ut1;
    ASSERT_EQ(utc_us_to_tai(t, tai), Status::kOk);
    ASSERT_EQ(utc_us_to_tt(t, tt), Status::kOk);
    ASSERT_EQ(utc_us_to_ut1(t, -0.3, ut1), Status::kOk);
    EXPECT_NEAR(jd_diff_s(tai, a1, a2), 0.0, 2e-6);
    EXPECT_NEAR(jd_diff_s(tt, t1, t2), 0.0, 2e-6);
    EXPECT_NEAR(jd_diff_s(ut1, b1, b2), 0.0, 2e-6);
  }
}

TEST(TimeScales, TwoPartDatesKeepMicroseconds) {
  // One microsecond apart must stay one microsecond apart (a one-part JD resolves ~40 us).
  JulianDate a, b;
  ASSERT_EQ(utc_us_to_tt(1622520720250000LL, a), Status::kOk);
  ASSERT_EQ(utc_us_to_tt(1622520720250001LL, b), Status::kOk);
  EXPECT_NEAR(((b.jd1 - a.jd1) + (b.jd2 - a.jd2)) * 86400.0, 1e-6, 1e-10);
}

TEST(TimeScales, LeapSecondInsideABatch) {
  // 2016-12-31T23:59:59.5, 23:59:60.5 and 2017-01-01T00:00:00.5 UTC are 1 s apart each in TAI.
  const std::int64_t t59 = 1483228799LL * 1000000 + 500000;
  const UtcTime a{t59, false}, leap{t59, true}, b{t59 + 1000000, false};
  JulianDate ta, tl, tb;
  ASSERT_EQ(utc_to_tai(a, ta), Status::kOk);
  ASSERT_EQ(utc_to_tai(leap, tl), Status::kOk);
  ASSERT_EQ(utc_to_tai(b, tb), Status::kOk);
  EXPECT_NEAR(((tl.jd1 - ta.jd1) + (tl.jd2 - ta.jd2)) * 86400.0, 1.0, 1e-9);
  EXPECT_NEAR(((tb.jd1 - tl.jd1) + (tb.jd2 - tl.jd2)) * 86400.0, 1.0, 1e-9);
  double dt = 0;
  ASSERT_EQ(utc_elapsed_s(a, b, dt), Status::kOk);
  EXPECT_NEAR(dt, 2.0, 1e-9);
  // ERFA agrees on the leap second itself.
  double u1, u2, a1, a2;
  ASSERT_EQ(eraDtf2d("UTC", 2016, 12, 31, 23, 59, 60.5, &u1, &u2), 0);
  ASSERT_GE(eraUtctai(u1, u2, &a1, &a2), 0);  // 1 = "dubious year" (after the table)
  EXPECT_NEAR(jd_diff_s(tl, a1, a2), 0.0, 2e-6);
  // And back: TAI inside the leap second maps to 23:59:60.
  UtcTime back;
  ASSERT_EQ(tai_to_utc(tl, back), Status::kOk);
  EXPECT_TRUE(back.leap_second);
  EXPECT_EQ(back.t_utc_us, t59);
  UtcTime moved;
  ASSERT_EQ(utc_plus_seconds(a, 1.0, moved), Status::kOk);
  EXPECT_TRUE(moved.leap_second);
  // UT1 runs on through the leap second.
  JulianDate ua, ul;
  ASSERT_EQ(utc_to_ut1(a, 0.4, ua), Status::kOk);
  ASSERT_EQ(utc_to_ut1(leap, 0.4, ul), Status::kOk);
  EXPECT_NEAR(((ul.jd1 - ua.jd1) + (ul.jd2 - ua.jd2)) * 86400.0, 1.0, 1e-9);
}

TEST(TimeScales, LeapSecondFlagOnAnOrdinaryDayIsRejected) {
  JulianDate out{1.0, 0.0};
  EXPECT_EQ(utc_to_tai(UtcTime{1483142399LL * 1000000, true}, out), Status::kInvalidInput);
  EXPECT_EQ(out.jd1, 1.0);
  EXPECT_EQ(utc_us_to_tai(0, out), Status::kInvalidInput);  // 1970: before the table
}

TEST(TimeScales, TaiToUtcRoundTrips) {
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<std::int64_t> t_us(63072000LL * 1000000, 2208988800LL * 1000000);
  for (int k = 0; k < 1000; ++k) {
    const UtcTime u{t_us(rng), false};
    JulianDate tai;
    ASSERT_EQ(utc_to_tai(u, tai), Status::kOk);
    UtcTime back;
    ASSERT_EQ(tai_to_utc(tai, back), Status::kOk);
    EXPECT_EQ(back.t_utc_us, u.t_utc_us);
    EXPECT_FALSE(back.leap_second);
  }
}

TEST(LeapSecondsList, SystemFileMatchesBuiltinTable) {
  std::ifstream in("/usr/share/zoneinfo/leap-seconds.list");
  if (!in) GTEST_SKIP() << "tzdata's leap-seconds.list is not installed";
  std::stringstream ss;
  ss << in.rdbuf();
  LeapSecondTable t;
  const LeapSecondsParseResult r = parse_leap_seconds_list(ss.str(), t);
  ASSERT_EQ(r.status, Status::kOk) << "line " << r.error_line;
  const LeapSecondTable& b = LeapSecondTable::builtin();
  ASSERT_GE(t.size(), b.size());
  for (int i = 0; i < b.size(); ++i) {
    EXPECT_EQ(t.entry(i).utc_s, b.entry(i).utc_s);
    EXPECT_EQ(t.entry(i).tai_minus_utc_s, b.entry(i).tai_minus_utc_s);
  }
  EXPECT_GT(t.expires_utc_s(), b.entry(b.size() - 1).utc_s);
}

TEST(LeapSecondsList, MalformedLineIsReportedWithItsNumber) {
  LeapSecondTable t;
  const std::string text = "# header\n2272060800\t10\t# 1 Jan 1972\n2287785600 eleven\n";
  const LeapSecondsParseResult r = parse_leap_seconds_list(text, t);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_EQ(r.error_line, 3);
  EXPECT_EQ(t.size(), 0);  // untouched
  // A step of 2 s is not a leap second.
  const LeapSecondsParseResult r2 =
      parse_leap_seconds_list("2272060800 10\n2287785600 12\n", t);
  EXPECT_NE(r2.status, Status::kOk);
}

TEST(TimeScales, TdbMinusTtWithin20MicrosecondsOfEraDtdb) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> d(-15000.0, 15000.0);
  for (int k = 0; k < 500; ++k) {
    const JulianDate tt{kJulianDateJ2000, d(rng)};
    // Geocentric (u = v = 0): ERFA's full Fairhead & Bretagnon series.
    EXPECT_NEAR(tdb_minus_tt_s(tt), eraDtdb(tt.jd1, tt.jd2, 0.5, 0.0, 0.0, 0.0), 20e-6);
  }
}
