// `dss solve` on a log and configuration written by hand from docs/file-formats.md alone
// (test/data/handwritten_*): every non-blank line gives one fix line, malformed ones an error
// with their line number, and the run goes on.
#include <gtest/gtest.h>

#include "run_tool.hpp"

TEST(HandwrittenLog, EveryLineGivesOneFixAndErrorsNameTheirLine) {
  const std::string data = DSS_TEST_DATA;
  const auto run = dss::test::run_dss("solve --config " + data + "/handwritten_config.json --log " +
                                      data + "/handwritten_log.jsonl");
  // Exit status 1: some lines were rejected and no fix is valid (docs/host-inputs.md).
  ASSERT_EQ(run.exit_code, 1) << run.stderr_text;
  ASSERT_EQ(run.lines.size(), 7u) << run.stderr_text;
  // Line 1 is docs/file-formats.md's own example: one star cannot make a fix.
  EXPECT_FALSE(run.lines[0]["valid"].get<bool>());
  EXPECT_EQ(run.lines[0]["t"], "2021-06-01T04:12:00.250Z");
  EXPECT_NE(run.lines[0]["error"].get<std::string>().find("fewer than 3"), std::string::npos);
  // Lines 2 and 3: four stars whose hand-made vectors belong to no real site: their residuals
  // disagree with the noise model, so the integrity test refuses them (docs/integrity.md; with
  // four stars no exclusion is possible).
  for (int k : {1, 2}) {
    const auto& f = run.lines[static_cast<std::size_t>(k)];
    ASSERT_FALSE(f["valid"].get<bool>()) << f.dump();
    EXPECT_EQ(f["integrity"], "test failed: no exclusion restores consistency");
    EXPECT_NE(f["error"].get<std::string>().find("integrity"), std::string::npos);
  }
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
  ASSERT_EQ(run.exit_code, 1) << run.stderr_text;  // malformed lines: exit status 1
  // 3 malformed, the orientation-less line 4... is malformed; orientation 3 (lines 1-3) and 4.
  // Orientation 3 pools one frame of one star and the two inconsistent four-star frames: every
  // frame is refused, so the pool is one invalid fix saying why.
  bool found = false;
  for (const auto& f : run.lines) {
    if (f.value("integrity", "") == "test failed: no exclusion restores consistency" &&
        f.value("t", "") == "2021-06-01T04:12:00.250Z") {
      found = true;
      EXPECT_FALSE(f["valid"].get<bool>());
    }
  }
  EXPECT_TRUE(found) << run.stderr_text;
}

TEST(HandwrittenLog, LeapSecondFileFromTzdataGivesTheSameFixes) {
  const std::string data = DSS_TEST_DATA;
  const std::string tz = "/usr/share/zoneinfo/leap-seconds.list";
  if (!std::ifstream(tz)) GTEST_SKIP() << "tzdata's leap-seconds.list is not installed";
  const auto a = dss::test::run_dss("solve --log " + data + "/handwritten_log.jsonl");
  const auto b = dss::test::run_dss("solve --log " + data + "/handwritten_log.jsonl --leap-seconds " + tz);
  ASSERT_EQ(b.exit_code, a.exit_code) << b.stderr_text;
  EXPECT_EQ(a.lines, b.lines);
  dss::test::ScratchDir dir("dss_leapfile");
  const auto bad = dss::test::run_dss("solve --log " + data + "/handwritten_log.jsonl --leap-seconds " +
                                      dir.write("bad.list", "2272060800 10\n2287785600 x\n"));
  EXPECT_EQ(bad.exit_code, 1);  // an input file rejected (docs/host-inputs.md)
  EXPECT_NE(bad.stderr_text.find("bad.list: line 2"), std::string::npos) << bad.stderr_text;
  EXPECT_TRUE(bad.lines.empty());
}
