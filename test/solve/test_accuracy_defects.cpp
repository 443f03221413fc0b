// Defects an outside accuracy pass found in the pipelines (docs/integrity.md), each on logs
// synthesized by ERFA: a pool straddling a leap second and the frames after it (UT1 continuous,
// dut1_s being UT1 - UTC at the log's first frame), --unit-norm on pools beyond 16 frames and 64
// stars, the unit-norm fix's own covariance against its scatter, and identification from q_si at
// the apparent place (refraction and aberration removed) to a 10" tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <string>

#include "catalog/catalog.hpp"
#include "core/geodesy.hpp"
#include "core/rotations.hpp"
#include "catalog_candidates.hpp"
#include "erfa_log_generator.hpp"
#include "run_tool.hpp"

using namespace dss;

namespace {

double error_m(const nlohmann::json& fix, const test::GeneratedSite& s) {
  return north_east_offset_m(kWgs84, s.lat_rad, s.lon_rad, fix["lat_deg"].get<double>() * kRadPerDeg,
                             fix["lon_deg"].get<double>() * kRadPerDeg)
      .norm();
}

test::GeneratedSite leap_site() {
  test::GeneratedSite s;
  s.lat_rad = -0.52;
  s.lon_rad = 2.7;
  s.dut1_s = -0.41;  // UT1 - UTC at the log's first frame (before the leap; +0.59 s after it)
  s.xp_arcsec = 0.1;
  s.yp_arcsec = 0.3;
  return s;
}

// Frames at 23:55:00, 23:59:60.5 and 00:05:00 around the leap second at the end of 2016.
std::string leap_log(const test::GeneratedSite& site) {
  std::mt19937_64 rng(11);
  const test::GeneratedFrame frames[] = {
      {2016, 12, 31, 23, 55, 0.0, 0.4, 0.03, -0.02, 0, 0.0},
      {2016, 12, 31, 23, 59, 60.5, 1.9, -0.05, 0.04, 0, 0.0},
      {2017, 1, 1, 0, 5, 0.0, 3.3, 0.02, 0.06, 0, 1.0},  // UT1 - UTC is 1 s larger after the leap
  };
  std::string log;
  for (const auto& f : frames) log += test::generate_log_line(site, f, rng) + "\n";
  return log;
}

}  // namespace

TEST(AccuracyDefects, PoolAcrossALeapSecondFullReductionAndFastPath) {
  const test::GeneratedSite site = leap_site();
  test::ScratchDir dir("dss_leap_pool");
  const std::string log = dir.write("log.jsonl", leap_log(site));
  const std::string cfg = dir.write("config.json", test::generate_config(site));
  // 0 s: every frame a full reduction; 600 s: the later frames on the fast path from the first.
  for (const char* fast : {"0", "600"}) {
    const auto run = test::run_dss("solve --config " + cfg + " --log " + log + " --batch 3 --fast-path-max-s " + fast);
    ASSERT_EQ(run.lines.size(), 1u) << run.stderr_text;
    ASSERT_TRUE(run.lines[0]["valid"].get<bool>()) << run.lines[0].dump();
    EXPECT_EQ(run.lines[0]["n_frames"].get<int>(), 3);
    EXPECT_LE(error_m(run.lines[0], site), 0.25) << "fast path " << fast << " s: " << run.lines[0].dump();
    EXPECT_NE(run.stderr_text.find("crosses a leap second"), std::string::npos) << run.stderr_text;
  }
}

TEST(AccuracyDefects, SingleFramesAfterALeapSecond) {
  const test::GeneratedSite site = leap_site();
  test::ScratchDir dir("dss_leap_single");
  const std::string log = dir.write("log.jsonl", leap_log(site));
  const std::string cfg = dir.write("config.json", test::generate_config(site));
  const auto run = test::run_dss("solve --config " + cfg + " --log " + log);
  ASSERT_EQ(run.lines.size(), 3u) << run.stderr_text;
  for (const auto& fix : run.lines) {
    ASSERT_TRUE(fix["valid"].get<bool>()) << fix.dump() << run.stderr_text << leap_log(site);
    EXPECT_LE(error_m(fix, site), 0.25) << fix.dump();
  }
  EXPECT_NE(run.stderr_text.find("crosses a leap second"), std::string::npos) << run.stderr_text;
}

namespace {

test::GeneratedSite noisy_site() {
  test::GeneratedSite s;
  s.lat_rad = 0.71;
  s.lon_rad = -1.3;
  s.dut1_s = -0.2;
  // The boresight 40 deg from the vertical: the field's normal matrix couples the vertical with
  // the horizontal, where the unit-norm solve's covariance differs from eq. 25's.
  s.c_sa = rotation_from_vector(Vec3(0.0, 40.0 * kRadPerDeg, 0.0));
  return s;
}

// The line with the configuration's noise (7.2" per axis on each star, 3.6" on each
// inclinometer angle, generate_config) added to its measurements.
std::string with_noise(const std::string& line, std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  nlohmann::json j = nlohmann::json::parse(line);
  for (auto& st : j["stars"]) {
    Vec3 v(st["v"][0].get<double>(), st["v"][1].get<double>(), st["v"][2].get<double>());
    const Vec3 a = v.unitOrthogonal(), b = v.cross(a);
    v = (v + 7.2 * kRadPerArcsec * (n01(rng) * a + n01(rng) * b)).normalized();
    st["v"] = {v.x(), v.y(), v.z()};
  }
  for (const char* axis : {"x_deg", "y_deg"})
    j["incl"][axis] = j["incl"][axis].get<double>() + 3.6 / 3600.0 * n01(rng);
  return j.dump();
}

// `copies` noisy copies of each of `frames` orientations, in order.
std::string noisy_log(const test::GeneratedSite& site, int frames, int copies, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::string log;
  for (int k = 0; k < frames; ++k) {
    const test::GeneratedFrame f{2021, 3, 14, 2, 10, 1.0 + 0.5 * k, 0.3 + 0.31 * k, 0.05, -0.03, 0};
    const std::string clean = test::generate_log_line(site, f, rng);
    for (int c = 0; c < copies; ++c) log += with_noise(clean, rng) + "\n";
  }
  return log;
}

}  // namespace

TEST(AccuracyDefects, UnitNormHonouredForPoolsBeyondSixteenFramesAndSixtyFourStars) {
  const test::GeneratedSite site = noisy_site();
  test::ScratchDir dir("dss_unit_norm_pool");
  const std::string log = dir.write("log.jsonl", noisy_log(site, 20, 1, 3));
  const std::string cfg = dir.write("config.json", test::generate_config(site));
  const auto plain = test::run_dss("solve --config " + cfg + " --log " + log + " --batch 20");
  const auto unit = test::run_dss("solve --config " + cfg + " --log " + log + " --batch 20 --unit-norm");
  ASSERT_EQ(plain.lines.size(), 1u) << plain.stderr_text;
  ASSERT_EQ(unit.lines.size(), 1u) << unit.stderr_text;
  const auto& p = plain.lines[0];
  const auto& u = unit.lines[0];
  ASSERT_TRUE(p["valid"].get<bool>() && u["valid"].get<bool>()) << p.dump() << u.dump();
  EXPECT_EQ(u["n_stars"].get<int>(), 200);
  EXPECT_EQ(u["n_frames"].get<int>(), 20);
  // The exact solve on the sphere is another estimate than eq. 25 normalised: with noise the two
  // differ (by a fraction of sigma_geo), and each is within its own error ellipse of the truth.
  const double dlat_m = (u["lat_deg"].get<double>() - p["lat_deg"].get<double>()) * kRadPerDeg * 6.37e6;
  const double dlon_m = (u["lon_deg"].get<double>() - p["lon_deg"].get<double>()) * kRadPerDeg * 6.37e6 *
                        std::cos(site.lat_rad);
  std::printf("200 stars, 20 frames: unit-norm - linear = %.4f m north, %.4f m east; sigma_geo %.2f / %.2f m\n",
              dlat_m, dlon_m, u["sigma_geo_m"].get<double>(), p["sigma_geo_m"].get<double>());
  EXPECT_GT(std::hypot(dlat_m, dlon_m), 1e-4);
  for (const auto* fix : {&p, &u}) EXPECT_LE(error_m(*fix, site), 5.0 * (*fix)["sigma_geo_m"].get<double>());
}

TEST(AccuracyDefects, UnitNormCovarianceMatchesItsScatter) {
  const test::GeneratedSite site = noisy_site();
  constexpr int kCopies = 1500;
  test::ScratchDir dir("dss_unit_norm_cov");
  const std::string log = dir.write("log.jsonl", noisy_log(site, 1, kCopies, 5));
  const std::string cfg = dir.write("config.json", test::generate_config(site));
  double ratio[2] = {0, 0};
  for (int unit_norm = 0; unit_norm < 2; ++unit_norm) {
    const auto run = test::run_dss("solve --config " + cfg + " --log " + log + (unit_norm ? " --unit-norm" : ""));
    ASSERT_EQ(run.lines.size(), static_cast<std::size_t>(kCopies)) << run.stderr_text;
    double emp = 0.0, pred = 0.0;
    for (const auto& fix : run.lines) {
      ASSERT_TRUE(fix["valid"].get<bool>()) << fix.dump();
      const Vec2 ne = north_east_offset_m(kWgs84, site.lat_rad, site.lon_rad, fix["lat_deg"].get<double>() * kRadPerDeg,
                                          fix["lon_deg"].get<double>() * kRadPerDeg);
      emp += ne.squaredNorm();
      pred += fix["cov_north_east_m2"][0][0].get<double>() + fix["cov_north_east_m2"][1][1].get<double>();
    }
    ratio[unit_norm] = std::sqrt(pred / emp);
  }
  std::printf("predicted / empirical horizontal sigma over %d noisy copies: linear %.3f, unit-norm %.3f\n",
              kCopies, ratio[0], ratio[1]);
  // 1500 samples: the empirical sigma is known to about 2 %.
  EXPECT_NEAR(ratio[1], 1.0, 0.06);
  EXPECT_NEAR(ratio[0], 1.0, 0.06);
}

TEST(AccuracyDefects, IdentificationAtTheApparentPlaceTiltedSixtyThreeDegreesInAir) {
  test::GeneratedSite site;
  site.lat_rad = 0.62;
  site.lon_rad = 0.4;
  site.dut1_s = 0.15;
  site.pressure_hpa = 1013.0;
  site.temp_c = 5.0;
  site.rh = 0.5;
  test::CandidateOptions opt;
  opt.write_radec = false;
  opt.write_id = false;  // identification from q_si alone (the exact C_SI of the generator)
  std::string log;
  int frames = 0;
  // The tracker mounted 55 deg off the inclinometer's axis about its y axis, the inclinometer
  // tilted 8 deg about the same axis one way, then the other: the boresight 63 deg and 47 deg
  // from the zenith (stars near 27 deg of elevation, 2' of refraction), two headings each.
  site.c_sa = rotation_from_vector(Vec3(0.0, 55.0 * kRadPerDeg, 0.0));
  for (int k = 0; k < 4; ++k) {
    const double beta = (k < 2 ? 8.0 : -8.0) * kRadPerDeg;
    const test::GeneratedFrame f{2023, 11, 2, 21, 40, 5.0 + k, 0.2 + 1.57 * k, beta, 0.0, 0};
    double ra, dec;
    test::boresight_radec_deg(site, f, ra, dec);
    log += test::generate_log_line_from(site, f, test::catalog_stars_near(ra, dec), opt) + "\n";
    ++frames;
  }
  test::ScratchDir dir("dss_identify_apparent");
  const std::string log_path = dir.write("log.jsonl", log);
  const std::string cfg = dir.write("config.json", test::generate_config(site));
  const auto run = test::run_dss("solve --config " + cfg + " --log " + log_path + " --identify-tolerance-arcsec 10");
  ASSERT_EQ(run.lines.size(), static_cast<std::size_t>(frames)) << run.stderr_text;
  for (const auto& fix : run.lines) {
    ASSERT_TRUE(fix["valid"].get<bool>()) << fix.dump() << log.substr(log.find("incl"), 80);
    EXPECT_EQ(fix["n_stars"].get<int>(), 10) << fix.dump();
    EXPECT_LE(error_m(fix, site), 1.0) << fix.dump();
  }
  EXPECT_NE(run.stderr_text.find("by attitude: 40 matched, 0 ambiguous, 0 no match"), std::string::npos)
      << run.stderr_text;
}
