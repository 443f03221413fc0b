// The live table of dss hil / dss decode: columns, invalid fixes, runs without truth, the status
// line, the summary, and what a terminal without cursor control gets.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tools/fix_table.hpp"
#include "tools/fix_truth.hpp"

using namespace dss::tools;
using json = nlohmann::ordered_json;

namespace {

json valid_fix() {
  return json::parse(R"({"type":"fix","t":"2021-06-01T04:12:00.526175Z","lat_deg":5.394215347271795,
    "lon_deg":-109.52720382611473,"sigma_geo_m":241.5350799560547,
    "cov_north_east_m2":[[26309.9,3446.4],[3446.4,32029.3]],"n_stars":10,"n_frames":1,
    "rms_residual_arcsec":4.11,"valid":true,"seq":8,"flags":1,"outliers_rejected":false,
    "default_calibration":false,"ill_conditioned":false,"stale":false,"moving":false})");
}

json invalid_fix() {
  return json::parse(R"({"type":"fix","t":"2021-06-01T04:12:00.022499Z","valid":false,
    "error":"fewer than 3 stars","seq":7,"flags":16,"outliers_rejected":false,
    "default_calibration":true,"ill_conditioned":false,"stale":true,"moving":false,"n_stars":0})");
}

json status(const char* tracker, const char* incl) {
  json s = json::parse(R"({"type":"status","seq":2,"uptime_s":12.34,"time_set":true,"moving":false,
    "settling":false,"storage_fault":false,"last_error":{"source":"none","code":0,"uptime_ms":0},
    "loop_max_us":812,"fixes_sent":12,"fixes_invalid":1,"fixes_held":0,"fixes_stale":2,
    "link_bad_frames":3,"link_tx_dropped":0})");
  s["tracker"] = {{"state", tracker}, {"counters", json::object()}};
  s["inclinometer"] = {{"state", incl}, {"counters", json::object()}};
  return s;
}

const Truth kTruth{5.395239, -109.525048, 0.0};

// Column i (0-based) of a table line, split on runs of blanks.
std::string column(const std::string& line, std::size_t i) {
  std::size_t pos = 0, n = 0;
  for (;;) {
    pos = line.find_first_not_of(' ', pos);
    if (pos == std::string::npos) return "";
    const std::size_t end = line.find(' ', pos);
    if (n++ == i) return line.substr(pos, end - pos);
    if (end == std::string::npos) return "";
    pos = end;
  }
}

std::string run_table(TableStyle style, const std::vector<json>& lines, const FixSummary& summary) {
  char* buf = nullptr;
  std::size_t size = 0;
  std::FILE* out = open_memstream(&buf, &size);
  LiveTable table(out, style);
  for (const auto& l : lines) table.add(l);
  table.finish(summary);
  std::fclose(out);
  std::string s(buf, size);
  std::free(buf);
  return s;
}

}  // namespace

TEST(FixTable, ErrorAgainstTheTruthIsTheGreatCircleDistance) {
  json f = valid_fix();
  add_error_against_truth(f, kTruth);
  // 0.0010237 deg of latitude south and 0.0021558 deg of longitude west at 5.4 deg latitude:
  // about 113.2 m and 238.9 m on the ground, 264 m in all.
  EXPECT_NEAR(f["error_m"].get<double>(), 263.8, 0.5);
  EXPECT_TRUE(f["within_3_sigma"].get<bool>());
  json bad = invalid_fix();
  add_error_against_truth(bad, kTruth);
  EXPECT_FALSE(bad.contains("error_m"));
}

TEST(FixTable, HeaderAndRowColumnsLineUp) {
  json f = valid_fix();
  add_error_against_truth(f, kTruth);
  const std::string header = table_header();
  const std::string row = table_row(7, f, {"ok", "stale"});
  // Each value ends where its header ends (right-aligned numbers) or starts where it starts.
  for (const char* name : {"lat deg", "lon deg", "sigma m", "error m", "err/sig", "stars"}) {
    const std::size_t end = header.find(name) + std::string(name).size();
    ASSERT_NE(header.find(name), std::string::npos) << name;
    EXPECT_NE(row[end - 1], ' ') << name << "\n" << header << "\n" << row;
    EXPECT_EQ(row[end], ' ') << name;
  }
  EXPECT_EQ(header.find("tracker"), row.find("ok"));
  EXPECT_EQ(header.find("incl"), row.find("stale"));
  EXPECT_EQ(column(row, 0), "7");
  EXPECT_EQ(column(row, 1), "04:12:00.526");
  EXPECT_EQ(column(row, 2), "5.394215");
  EXPECT_EQ(column(row, 3), "-109.527204");
  EXPECT_EQ(column(row, 4), "241.5");
  EXPECT_EQ(column(row, 5), "263.8");
  EXPECT_EQ(column(row, 6), "1.09");
  EXPECT_EQ(column(row, 7), "yes");
  EXPECT_EQ(column(row, 8), "10");
  EXPECT_EQ(column(row, 11), "-");  // no flags
}

TEST(FixTable, InvalidFixShowsNoPositionAndWhy) {
  const std::string row = table_row(1, invalid_fix(), {});
  for (std::size_t i = 2; i <= 7; ++i) EXPECT_EQ(column(row, i), "-") << row;
  EXPECT_EQ(column(row, 8), "0");
  EXPECT_EQ(column(row, 9), "-");  // no STATUS yet: health unknown
  EXPECT_NE(row.find("default-cal,stale no fix: fewer than 3 stars"), std::string::npos) << row;
  // A fix that says valid but lost its position fields (hand-written input) still shows dashes.
  json f = valid_fix();
  f.erase("lat_deg");
  EXPECT_EQ(column(table_row(1, f, {}), 2), "-");
}

TEST(FixTable, WithoutTruthTheErrorColumnsAreDashes) {
  const std::string row = table_row(3, valid_fix(), {"ok", "ok"});
  EXPECT_EQ(column(row, 4), "241.5");
  EXPECT_EQ(column(row, 5), "-");
  EXPECT_EQ(column(row, 6), "-");
  EXPECT_EQ(column(row, 7), "-");
  FixSummary s;
  s.add(valid_fix());
  s.add(invalid_fix());
  EXPECT_EQ(s.text(), "2 fixes, 1 valid; no truth to measure the error against");
}

TEST(FixTable, OutsideThreeSigmaSaysNo) {
  json f = valid_fix();
  f["sigma_geo_m"] = 50.0;
  add_error_against_truth(f, kTruth);
  EXPECT_FALSE(f["within_3_sigma"].get<bool>());
  const std::string row = table_row(1, f, {});
  EXPECT_EQ(column(row, 6), "5.28");
  EXPECT_EQ(column(row, 7), "NO");
}

TEST(FixTable, FlagsHaveShortNames) {
  json f = valid_fix();
  EXPECT_EQ(fix_flags_text(f), "-");
  f["outliers_rejected"] = true;
  f["moving"] = true;
  EXPECT_EQ(fix_flags_text(f), "outliers,moving");
  f["ill_conditioned"] = true;
  f["default_calibration"] = true;
  f["stale"] = true;
  EXPECT_EQ(fix_flags_text(f), "outliers,default-cal,ill-cond,stale,moving");
}

TEST(FixTable, SummaryCountsErrorsOfValidFixes) {
  FixSummary s;
  for (double e : {30.0, 40.0, 400.0}) {
    json f = valid_fix();
    f["sigma_geo_m"] = 100.0;
    f["error_m"] = e;
    f["within_3_sigma"] = e <= 300.0;
    s.add(f);
  }
  s.add(invalid_fix());
  EXPECT_EQ(s.fixes(), 4);
  EXPECT_EQ(s.valid(), 3);
  EXPECT_EQ(s.within_3_sigma(), 2);
  EXPECT_NEAR(s.rms_error_m(), std::sqrt((900.0 + 1600.0 + 160000.0) / 3.0), 1e-9);
  EXPECT_DOUBLE_EQ(s.worst_sigma_ratio(), 4.0);
  EXPECT_EQ(s.text(), "4 fixes, 3 valid; RMS error 232.7 m; worst 4.00 sigma; 2 of 3 within 3 sigma (67 %)");
}

TEST(FixTable, StatusTextNamesHealthCountersAndLastError) {
  json s = status("ok", "stale");
  EXPECT_EQ(status_text(s),
            "up 12.3 s | tracker ok, incl stale | fixes 12 sent, 1 invalid, 2 stale, 0 held | link 3 bad, "
            "0 dropped | loop max 812 us");
  s["time_set"] = false;
  s["moving"] = true;
  s["last_error"] = {{"source", "inclinometer"}, {"code", 4}, {"uptime_ms", 9500}};
  const std::string t = status_text(s);
  EXPECT_NE(t.find("up 12.3 s, time not set, moving |"), std::string::npos) << t;
  EXPECT_NE(t.find("| last error inclinometer 4 at 9.5 s"), std::string::npos) << t;
}

TEST(FixTable, NaksAndSettingsGetALineAcksDoNot) {
  EXPECT_EQ(event_text(json{{"type", "ack"}, {"command", 16}}), "");
  EXPECT_EQ(event_text(json{{"type", "nak"}, {"command", 0x13}, {"command_seq", 5}, {"reason", "bad_crc"}}),
            "NAK of command 0x13 (seq 5): bad_crc");
  const json settings = {{"type", "settings"},
                         {"calibration_set", true},
                         {"noise", {{"sigma_star_arcsec", 7.2}, {"sigma_incl_arcsec", 3.6}}},
                         {"batch", {{"frames_per_fix", 1}}}};
  EXPECT_EQ(event_text(settings),
            "settings read back: calibration set, noise 7.20\"/3.60\", 1 frame per fix");
}

TEST(FixTable, RowsTakeTheHealthOfTheLatestStatus) {
  const std::string out = run_table({}, {valid_fix(), status("ok", "stale"), valid_fix()}, {});
  const auto first = out.find('\n'), second = out.find('\n', first + 1), third = out.find('\n', second + 1);
  const std::string row1 = out.substr(first + 1, second - first - 1);
  EXPECT_EQ(column(row1, 0), "1");
  EXPECT_EQ(column(row1, 9), "-");
  const std::string status_line = out.substr(second + 1, third - second - 1);
  EXPECT_EQ(status_line.rfind("status: up 12.3 s | tracker ok, incl stale", 0), 0u) << out;
  const std::string row2 = out.substr(third + 1, out.find('\n', third + 1) - third - 1);
  EXPECT_EQ(column(row2, 9), "ok");
  EXPECT_EQ(column(row2, 10), "stale");
}

TEST(FixTable, WithoutAnsiNoEscapesAndStatusOnlyWhenHealthChanges) {
  const std::vector<json> lines = {status("ok", "ok"), valid_fix(), status("ok", "ok"), status("ok", "stale"),
                                   valid_fix()};
  const std::string out = run_table({.ansi = false}, lines, {});
  EXPECT_EQ(out.find('\033'), std::string::npos);
  EXPECT_EQ(out.find('\r'), std::string::npos);
  std::size_t n = 0;
  for (std::size_t p = out.find("status:"); p != std::string::npos; p = out.find("status:", p + 1)) ++n;
  EXPECT_EQ(n, 2u) << out;
  EXPECT_EQ(out.rfind("0 fixes, 0 valid\n"), out.size() - 17) << out;
}

TEST(FixTable, AnsiRewritesTheStatusLineInPlace) {
  const std::string out =
      run_table({.ansi = true, .width = 31}, {status("ok", "ok"), valid_fix(), status("error", "ok")}, {});
  // Drawn without a newline, erased ("\r" + clear to end of line) before the next row.
  EXPECT_NE(out.find("\033[7mstatus: up 12.3 s | tracker ok\033[0m\r\033[K"), std::string::npos) << out;
  EXPECT_NE(out.find("   1  04:12:00.526"), std::string::npos);
  // The last one stays on screen, in full, above the summary.
  EXPECT_NE(out.find("status: up 12.3 s | tracker error, incl ok | fixes 12 sent"), std::string::npos) << out;
}

TEST(FixTable, TruthFileIsCheckedWhenRead) {
  const std::string path = testing::TempDir() + "truth.json";
  std::string error;
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs("{\"lat_deg\": 43.5, \"lon_deg\": -79.25, \"h_m\": 120, \"calibration\": {}}\n", f);
    std::fclose(f);
  }
  const auto t = read_truth_file(path, error);
  ASSERT_TRUE(t) << error;
  EXPECT_DOUBLE_EQ(t->lat_deg, 43.5);
  EXPECT_DOUBLE_EQ(t->lon_deg, -79.25);
  EXPECT_DOUBLE_EQ(t->h_m, 120.0);
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs("{\"lat_deg\": 95, \"lon_deg\": 0}\n", f);
    std::fclose(f);
  }
  EXPECT_FALSE(read_truth_file(path, error));
  EXPECT_NE(error.find("lat_deg"), std::string::npos);
  EXPECT_FALSE(read_truth_file(path + ".missing", error));
  EXPECT_NE(error.find("cannot read"), std::string::npos);
}

TEST(FixTable, FrozenStatusLineIsNotRedrawn) {
  char* buf = nullptr;
  std::size_t size = 0;
  std::FILE* out = open_memstream(&buf, &size);
  LiveTable table(out, {.ansi = true});
  table.add(status("ok", "ok"));
  table.freeze();
  std::fflush(out);
  const std::size_t frozen_at = size;
  table.add(status("stale", "ok"));
  table.note("a message");
  std::fflush(out);
  EXPECT_EQ(size, frozen_at);  // nothing drawn after the freeze
  table.finish({});
  std::fclose(out);
  const std::string s(buf, size);
  std::free(buf);
  EXPECT_EQ(s.substr(frozen_at),
            "status: up 12.3 s | tracker stale, incl ok | fixes 12 sent, 1 invalid, 2 stale, "
            "0 held | link 3 bad, 0 dropped | loop max 812 us\n\033[1m0 fixes, 0 valid\033[0m\n");
}
