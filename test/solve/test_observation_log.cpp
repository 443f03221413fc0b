#include <gtest/gtest.h>

#include <sstream>

#include "host/observation_log.hpp"

using namespace dss;
using namespace dss::host;

TEST(ObservationLog, DesignExampleParses) {
  const auto r = parse_observation_line(
      R"({"t": "2021-06-01T04:12:00.250Z", "stars": [{"id": 1234, "v": [0.01, -0.02, 0.9997],
          "ra": 101.2871, "dec": -16.7161, "pmra": -546.0, "pmdec": -1223.1, "mag": 1.2}],
          "incl": {"x_deg": 0.0123, "y_deg": -0.0051, "temp_c": 21.4}, "q_si": [1, 0, 0, 0],
          "orientation": 3})",
      5);
  ASSERT_TRUE(r.frame) << r.error;
  const ObservationFrame& f = *r.frame;
  EXPECT_EQ(f.line, 5);
  EXPECT_EQ(f.utc.t_utc_us, 1622520720250000LL);
  ASSERT_EQ(f.stars.size(), 1u);
  EXPECT_EQ(*f.stars[0].id, 1234u);
  EXPECT_NEAR(f.stars[0].v_s.norm(), 1.0, 1e-15);
  EXPECT_EQ(*f.stars[0].pmdec_mas_per_yr, -1223.1);
  EXPECT_FALSE(f.stars[0].plx_mas);
  EXPECT_EQ(f.incl->temp_c, 21.4);
  EXPECT_EQ(*f.orientation, 3);
  EXPECT_EQ(f.q_si->w(), 1.0);
}

TEST(ObservationLog, MalformedLinesNameTheLineAndTheField) {
  struct Case { const char* line; const char* what; };
  const Case cases[] = {
      {R"({"stars": []})", "line 9: t"},
      {R"({"t": "2021-06-01 04:12:00Z", "stars": []})", "not ISO 8601"},
      {R"({"t": "2021-02-29T00:00:00Z", "stars": []})", "not ISO 8601"},
      {R"({"t": "2021-06-01T04:12:00Z"})", "stars"},
      {R"({"t": "2021-06-01T04:12:00Z", "stars": [{"v": [0, 0]}]})", "stars[0].v"},
      {R"({"t": "2021-06-01T04:12:00Z", "stars": [{"v": [0, 0, 0]}]})", "unit vector"},
      {R"({"t": "2021-06-01T04:12:00Z", "stars": [{"v": [0, 0, 1], "id": -3}]})", "stars[0].id"},
      {R"({"t": "2021-06-01T04:12:00Z", "stars": [{"v": [0, 0, 1], "dec": 10}]})", "together"},
      {R"({"t": "2021-06-01T04:12:00Z", "stars": [], "incl": {"x_deg": 1}})", "incl"},
      {R"({"t": "2021-06-01T04:12:00Z", "stars": [], "incl": {"x_deg": 1, "y_deg": 0, "temp_c": 1e6}})",
       "incl.temp_c"},
      {R"({"t": "2021-06-01T04:12:00Z", "stars": [], "incl": {"x_deg": 1, "y_deg": 0, "temp_c": -200}})",
       "incl.temp_c"},
      {R"({"t": "2021-06-01T04:12:00Z", "stars": [], "q_si": [0, 0, 0, 0]})", "q_si"},
      {R"({"t": "2021-06-01T04:12:00Z", "stars": [], "orientation": 1.5})", "orientation"},
      {R"({"t": "2021-06-01T04:12:00Z", "stars": [)", "not valid JSON"},
  };
  for (const Case& c : cases) {
    const auto r = parse_observation_line(c.line, 9);
    EXPECT_FALSE(r.frame) << c.line;
    EXPECT_EQ(r.error.rfind("line 9: ", 0), 0u) << r.error;
    EXPECT_NE(r.error.find(c.what), std::string::npos) << r.error;
  }
}

TEST(ObservationLog, LeapSecondTimesAndFormatting) {
  astro::UtcTime t;
  ASSERT_TRUE(parse_iso8601_utc("2016-12-31T23:59:60.500Z", t));
  EXPECT_TRUE(t.leap_second);
  EXPECT_EQ(t.t_utc_us, 1483228799500000LL);
  EXPECT_EQ(format_iso8601_utc(t), "2016-12-31T23:59:60.500Z");
  EXPECT_FALSE(parse_iso8601_utc("2016-12-30T23:59:60.500Z", t));  // no leap second that day
  ASSERT_TRUE(parse_iso8601_utc("2021-06-01T04:12:00.1234567Z", t));
  EXPECT_EQ(t.t_utc_us % 1000000, 123457);
  EXPECT_EQ(format_iso8601_utc(t), "2021-06-01T04:12:00.123457Z");
  ASSERT_TRUE(parse_iso8601_utc("1999-12-31T23:59:59Z", t));
  EXPECT_EQ(format_iso8601_utc(t), "1999-12-31T23:59:59.000Z");
}

TEST(ObservationLog, ReaderSkipsBlankLinesAndCountsMalformed) {
  std::istringstream in(
      "{\"t\": \"2021-06-01T04:12:00Z\", \"stars\": []}\n\n  \nnot json\n"
      "{\"t\": \"2021-06-01T04:12:01Z\", \"stars\": []}\n");
  ObservationLogReader reader(in);
  LogLineResult r;
  ASSERT_TRUE(reader.next(r));
  EXPECT_TRUE(r.frame);
  ASSERT_TRUE(reader.next(r));
  EXPECT_FALSE(r.frame);
  EXPECT_EQ(r.error.rfind("line 4: ", 0), 0u);
  ASSERT_TRUE(reader.next(r));
  EXPECT_EQ(r.frame->line, 5);
  EXPECT_FALSE(reader.next(r));
  EXPECT_EQ(reader.malformed(), 1);
}
