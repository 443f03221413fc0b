// dss solve with the built-in catalog: records that carry only an id are looked up; records
// without ra/dec and without an id are identified from q_si. Frames made by ERFA from the
// catalog's own stars (brightest ten in the field).
#include <gtest/gtest.h>

#include <cmath>

#include "catalog/catalog.hpp"
#include "core/geodesy.hpp"
#include "catalog_candidates.hpp"
#include "erfa_log_generator.hpp"
#include "run_tool.hpp"

using namespace dss;

namespace {

test::GeneratedSite site() {
  test::GeneratedSite s;
  s.lat_rad = 0.83;
  s.lon_rad = -2.1;
  s.dut1_s = -0.12;
  s.xp_arcsec = 0.2;
  s.yp_arcsec = 0.35;
  s.pressure_hpa = 1010.0;
  s.temp_c = 8.0;
  return s;
}


double error_m(const nlohmann::json& fix, const test::GeneratedSite& s) {
  return north_east_offset_m(kWgs84, s.lat_rad, s.lon_rad, fix["lat_deg"].get<double>() * kRadPerDeg,
                             fix["lon_deg"].get<double>() * kRadPerDeg)
      .norm();
}

std::string make_log(const test::CandidateOptions& opt, int frames) {
  const test::GeneratedSite s = site();
  std::string log;
  for (int k = 0; k < frames; ++k) {
    test::GeneratedFrame f{2024, 9, 3, 6, 30, 5.0 + k, 0.7 + 1.3 * k, 0.04, -0.06, 0};
    double ra, dec;
    test::boresight_radec_deg(s, f, ra, dec);
    log += test::generate_log_line_from(s, f, test::catalog_stars_near(ra, dec), opt) + "\n";
  }
  return log;
}

}  // namespace

TEST(SolveCatalog, RecordsWithOnlyAnIdAreLookedUp) {
  test::CandidateOptions opt;
  opt.write_radec = false;
  test::ScratchDir dir("dss_cat_id");
  const auto log = dir.write("log.jsonl", make_log(opt, 3));
  const auto cfg = dir.write("config.json", test::generate_config(site()));
  const auto run = test::run_dss("solve --config " + cfg + " --log " + log);
  ASSERT_EQ(run.lines.size(), 3u) << run.stderr_text;
  for (const auto& fix : run.lines) {
    ASSERT_TRUE(fix["valid"].get<bool>()) << fix.dump();
    EXPECT_EQ(fix["n_stars"], 10);
    EXPECT_LE(error_m(fix, site()), 1.0) << fix.dump();
  }
  EXPECT_NE(run.stderr_text.find("catalog: 30 by id"), std::string::npos) << run.stderr_text;
}

TEST(SolveCatalog, StarsWithoutIdOrPlaceAreIdentifiedFromTheAttitude) {
  test::CandidateOptions opt;
  opt.write_radec = false;
  opt.write_id = false;
  test::ScratchDir dir("dss_cat_att");
  const auto log = dir.write("log.jsonl", make_log(opt, 3));
  const auto cfg = dir.write("config.json", test::generate_config(site()));
  const auto run = test::run_dss("solve --config " + cfg + " --log " + log);
  ASSERT_EQ(run.lines.size(), 3u) << run.stderr_text;
  for (const auto& fix : run.lines) {
    ASSERT_TRUE(fix["valid"].get<bool>()) << fix.dump();
    EXPECT_EQ(fix["n_stars"], 10);
    EXPECT_LE(error_m(fix, site()), 1.0) << fix.dump();
  }
  EXPECT_NE(run.stderr_text.find("by attitude: 30 matched"), std::string::npos) << run.stderr_text;
  // A magnitude the catalog star does not have is no match: rejected, counted, and the frame
  // is left with too few stars.
  std::string bad_log;
  {
    std::ifstream in(log);
    std::string line;
    while (std::getline(in, line)) {
      auto j = nlohmann::json::parse(line);
      for (auto& st : j["stars"]) st["mag"] = 15.0;
      bad_log += j.dump() + "\n";
    }
  }
  const auto bad = test::run_dss("solve --config " + cfg + " --log " + dir.write("bad.jsonl", bad_log));
  ASSERT_EQ(bad.lines.size(), 3u);
  EXPECT_FALSE(bad.lines[0]["valid"].get<bool>());
  EXPECT_NE(bad.stderr_text.find("0 matched, 0 ambiguous, 0 no match, 30 magnitude mismatch"),
            std::string::npos)
      << bad.stderr_text;
}
