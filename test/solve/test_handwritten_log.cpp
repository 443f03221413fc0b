// `dss solve` on a log and configuration written by hand from DESIGN.md §4 alone
// (test/data/handwritten_*): every non-blank line gives one fix line, malformed ones an error
// with their line number, and the run goes on.
#include <gtest/gtest.h>

#include "run_tool.hpp"

TEST(HandwrittenLog, EveryLineGivesOneFixAndErrorsNameTheirLine) {
  const std::string data = DSS_TEST_DATA;
  const auto run = dss::test::run_dss("solve --config " + data + "/handwritten_config.json --log " +
                                      data + "/handwritten_log.jsonl");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  ASSERT_EQ(run.lines.size(), 7u) << run.stderr_text;
  // Line 1 is DESIGN.md's own example: one star cannot make a fix.
  EXPECT_FALSE(run.lines[0]["valid"].get<bool>());
  EXPECT_EQ(run.lines[0]["t"], "2021-06-01T04:12:00.250Z");
  EXPECT_NE(run.lines[0]["error"].get<std::string>().find("fewer than 3"), std::string::npos);
  // Lines 2 and 3: four stars, a fix (the hand-made vectors do not belong to a real site).
  for (int k : {1, 2}) {
    const auto& f = run.lines[static_cast<std::size_t>(k)];
    ASSERT_TRUE(f["valid"].get<bool>()) << f.dump();
    EXPECT_EQ(f["n_stars"], 4);
    EXPECT_EQ(f["n_frames"], 1);
    for (const char* key : {"lat_deg", "lon_deg", "sigma_geo_m", "cov_north_east_m2",
                            "rms_residual_arcsec"}) {
      EXPECT_TRUE(f.contains(key)) << key;
    }
  }
  EXPECT_FALSE(run.lines[1].contains("heading_deg"));  // no q_si on line 2
  EXPECT_TRUE(run.lines[2].contains("heading_deg"));
  // Line 4: ra without dec. Line 6: broken JSON. Line 7: hour 25. Line 8: no incl.
  EXPECT_NE(run.lines[3]["error"].get<std::string>().find("line 4: stars[0].ra and dec"),
            std::string::npos);
  EXPECT_NE(run.lines[4]["error"].get<std::string>().find("line 6: not valid JSON"),
            std::string::npos);
  EXPECT_FALSE(run.lines[4].contains("t"));
  EXPECT_NE(run.lines[5]["error"].get<std::string>().find("line 7: t"), std::string::npos);
  EXPECT_EQ(run.lines[5]["t"], "2021-06-01T25:00:00Z");
  EXPECT_NE(run.lines[6]["error"].get<std::string>().find("line 8: no inclinometer"),
            std::string::npos);
  EXPECT_NE(run.stderr_text.find("3 malformed"), std::string::npos) << run.stderr_text;
}

TEST(HandwrittenLog, PerOrientationPoolsTheFramesOfOrientation3) {
  const std::string data = DSS_TEST_DATA;
  const auto run = dss::test::run_dss("solve --log " + data + "/handwritten_log.jsonl --per-orientation");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  // 3 malformed, the orientation-less line 4... is malformed; orientation 3 (lines 1-3) and 4.
  bool found = false;
  for (const auto& f : run.lines) {
    if (f.value("valid", false) && f["n_frames"] == 3) {
      found = true;
      EXPECT_EQ(f["n_stars"], 9);
      EXPECT_EQ(f["t"], "2021-06-01T04:12:00.750Z");  // mean time of the three frames
    }
  }
  EXPECT_TRUE(found) << run.stderr_text;
}
