// `dss solve` on logs synthesized by ERFA (independent of the project's forward model): no
// noise, sites anywhere, tilt up to 10 deg, 0 and 1000 hPa. The site must come back to 1 m.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <sstream>

#include "core/geodesy.hpp"
#include "core/rotations.hpp"
#include "erfa_log_generator.hpp"
#include "run_tool.hpp"

using namespace dss;

namespace {

// Twelve random scenarios per pressure; three under the sanitizers, where every dss run is
// ~30 times slower.
#if defined(__SANITIZE_ADDRESS__)
constexpr int kScenarios = 3;
#else
constexpr int kScenarios = 12;
#endif

struct Scenario {
  test::GeneratedSite site;
  std::vector<test::GeneratedFrame> frames;
};

Scenario random_scenario(std::mt19937_64& rng, double pressure_hpa, int n_frames) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  Scenario s;
  s.site.lat_rad = std::asin(0.98 * u(rng));
  s.site.lon_rad = kPi * u(rng);
  s.site.dut1_s = 0.9 * u(rng);
  s.site.xp_arcsec = 0.4 * u(rng);
  s.site.yp_arcsec = 0.4 * u(rng);
  s.site.pressure_hpa = pressure_hpa;
  s.site.temp_c = 15.0 * u(rng);
  s.site.rh = 0.8 * u01(rng);
  // The tracker turned 90 deg about its boresight and slightly misaligned: c_sa is no identity.
  s.site.c_sa = rotation_from_vector(Vec3(0.01 * u(rng), 0.01 * u(rng), 0.5 * kPi));
  std::uniform_int_distribution<int> year(1995, 2025), month(1, 12), day(1, 28), hour(0, 23),
      minute(0, 59);
  test::GeneratedFrame base{year(rng), month(rng), day(rng), hour(rng), minute(rng), 10.0};
  for (int k = 0; k < n_frames; ++k) {
    test::GeneratedFrame f = base;
    f.second = 10.0 + 0.5 * k;
    // Tilt up to 10 deg in total.
    const double tilt = 10.0 * kRadPerDeg * std::sqrt(u01(rng)), dir = kPi * u(rng);
    f.beta_rad = tilt * std::cos(dir);
    f.gamma_rad = tilt * std::sin(dir);
    f.heading_rad = kPi * u(rng);
    f.orientation = k / 2;
    s.frames.push_back(f);
  }
  return s;
}

double error_m(const nlohmann::json& fix, const test::GeneratedSite& site) {
  const Vec2 ne = north_east_offset_m(kWgs84, site.lat_rad, site.lon_rad,
                                      fix["lat_deg"].get<double>() * kRadPerDeg,
                                      fix["lon_deg"].get<double>() * kRadPerDeg);
  return ne.norm();
}

void run_scenarios(double pressure_hpa, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  double worst = 0.0, worst_heading_deg = 0.0;
  for (int sc = 0; sc < kScenarios; ++sc) {
    const Scenario s = random_scenario(rng, pressure_hpa, 4);
    test::ScratchDir dir("dss_e2e");
    std::string log;
    for (const auto& f : s.frames) log += test::generate_log_line(s.site, f, rng) + "\n";
    const std::string log_path = dir.write("log.jsonl", log);
    const std::string cfg_path = dir.write("config.json", test::generate_config(s.site));
    const test::ToolRun run = test::run_dss("solve --config " + cfg_path + " --log " + log_path);
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    ASSERT_EQ(run.lines.size(), s.frames.size()) << run.stderr_text;
    for (std::size_t k = 0; k < run.lines.size(); ++k) {
      const auto& fix = run.lines[k];
      ASSERT_TRUE(fix["valid"].get<bool>()) << fix.dump();
      EXPECT_EQ(fix["n_stars"].get<int>(), 10);
      const double e = error_m(fix, s.site);
      worst = std::max(worst, e);
      EXPECT_LE(e, 1.0) << "scenario " << sc << " frame " << k << ": " << fix.dump();
      ASSERT_TRUE(fix.contains("heading_deg"));
      double dh = std::remainder(fix["heading_deg"].get<double>() -
                                     s.frames[k].heading_rad * kDegPerRad, 360.0);
      worst_heading_deg = std::max(worst_heading_deg, std::fabs(dh));
    }
    // Pooled: the batches of 2 and each orientation.
    const test::ToolRun pooled =
        test::run_dss("solve --config " + cfg_path + " --log " + log_path + " --batch 2");
    ASSERT_EQ(pooled.lines.size(), 2u) << pooled.stderr_text;
    for (const auto& fix : pooled.lines) {
      ASSERT_TRUE(fix["valid"].get<bool>()) << fix.dump();
      EXPECT_EQ(fix["n_frames"].get<int>(), 2);
      EXPECT_LE(error_m(fix, s.site), 1.0) << fix.dump();
    }
    const test::ToolRun per_o =
        test::run_dss("solve --config " + cfg_path + " --log " + log_path + " --per-orientation");
    ASSERT_EQ(per_o.lines.size(), 2u) << per_o.stderr_text;
  }
  std::printf("dss solve on ERFA-synthesized logs at %.0f hPa: worst %.3f m, heading %.2e deg\n",
              pressure_hpa, worst, worst_heading_deg);
  EXPECT_LE(worst_heading_deg, 0.01);
}

}  // namespace

TEST(SolveEndToEnd, RecoversSiteToOneMetreWithoutAtmosphere) { run_scenarios(0.0, 1); }

TEST(SolveEndToEnd, RecoversSiteToOneMetreAtOneThousandHpa) { run_scenarios(1000.0, 2); }

TEST(SolveEndToEnd, BatchAcrossALeapSecond) {
  // Frames at 23:59:59.0 ... 00:00:01.0 around the leap second at the end of 2016, pooled.
  std::mt19937_64 rng(5);
  test::GeneratedSite site;
  site.lat_rad = 0.61;
  site.lon_rad = 2.1;
  site.dut1_s = -0.4;
  struct T { int y, mo, d, h, mi; double s; };
  const T times[] = {{2016, 12, 31, 23, 59, 59.0}, {2016, 12, 31, 23, 59, 59.5},
                     {2016, 12, 31, 23, 59, 60.0}, {2016, 12, 31, 23, 59, 60.5},
                     {2017, 1, 1, 0, 0, 0.0},      {2017, 1, 1, 0, 0, 0.5}};
  std::string log;
  for (const T& t : times) {
    // UT1 is continuous: UT1 - UTC steps by +1 s with the leap second.
    test::GeneratedFrame f{t.y, t.mo, t.d, t.h, t.mi, t.s, 1.0, 0.03, -0.02, 0, t.y == 2017 ? 1.0 : 0.0};
    log += test::generate_log_line(site, f, rng) + "\n";
  }
  // The configuration's dut1 (-0.4 s) is that of the batch's first frame; the pooled solve
  // runs the Earth on in SI seconds from there, through the leap second.
  test::ScratchDir dir("dss_leap");
  const std::string log_path = dir.write("log.jsonl", log);
  const std::string cfg_path = dir.write("config.json", test::generate_config(site));
  const test::ToolRun run = test::run_dss("solve --config " + cfg_path + " --log " + log_path + " --batch 6");
  ASSERT_EQ(run.lines.size(), 1u) << run.stderr_text;
  ASSERT_TRUE(run.lines[0]["valid"].get<bool>()) << run.lines[0].dump();
  EXPECT_EQ(run.lines[0]["n_frames"].get<int>(), 6);
  EXPECT_EQ(run.lines[0]["t"].get<std::string>(), "2016-12-31T23:59:60.250Z");
  EXPECT_LE(error_m(run.lines[0], site), 1.0) << run.lines[0].dump();
}
