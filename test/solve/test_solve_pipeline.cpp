// The pipeline's configuration terms, each checked against ERFA-synthesized frames: timing
// offset dt, deflection of the vertical, latitude bias dphi, inclinometer calibration, and the
// catalog hook for records without ra/dec.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <nlohmann/json.hpp>

#include "core/geodesy.hpp"
#include "erfa_log_generator.hpp"
#include "host/observation_log.hpp"
#include "host/solve_pipeline.hpp"

using namespace dss;
using namespace dss::host;

namespace {

test::GeneratedSite site() {
  test::GeneratedSite s;
  s.lat_rad = -0.62;
  s.lon_rad = 2.45;
  s.dut1_s = 0.21;
  s.xp_arcsec = 0.12;
  s.yp_arcsec = 0.33;
  s.pressure_hpa = 950.0;
  s.temp_c = 4.0;
  return s;
}

const test::GeneratedFrame kFrame{2023, 3, 14, 21, 7, 30.0, 1.1, 0.05, -0.08, 0};

ObservationFrame parse(const std::string& line) {
  const LogLineResult r = parse_observation_line(line, 1);
  EXPECT_TRUE(r.frame) << r.error;
  return *r.frame;
}

Config config_for(const test::GeneratedSite& s) {
  Config c;
  c.eop.dut1_s = s.dut1_s;
  c.eop.xp_rad = s.xp_arcsec * kRadPerArcsec;
  c.eop.yp_rad = s.yp_arcsec * kRadPerArcsec;
  c.atmosphere.pressure_hpa = s.pressure_hpa;
  c.atmosphere.temp_c = s.temp_c;
  return c;
}

FixRecord solve_one(const ObservationFrame& f, const Config& c, const PipelineOptions& o = {},
                    PipelineCounters* counters = nullptr) {
  const ObservationFrame* p = &f;
  return solve_frames(std::span<const ObservationFrame* const>(&p, 1), c, o, counters);
}

Vec2 offset_m(const FixRecord& fix, const test::GeneratedSite& s) {
  EXPECT_TRUE(fix.valid) << fix.error;
  return north_east_offset_m(kWgs84, s.lat_rad, s.lon_rad, fix.lat_deg * kRadPerDeg,
                             fix.lon_deg * kRadPerDeg);
}

}  // namespace

TEST(SolvePipeline, TimingOffsetIsAppliedAsStampedPlusDt) {
  const test::GeneratedSite s = site();
  std::mt19937_64 rng(1);
  auto j = nlohmann::json::parse(test::generate_log_line(s, kFrame, rng));
  // The true observation time is 0.25 s after the stamp: dt = true - stamped = +0.25 s.
  j["t"] = "2023-03-14T21:07:29.750Z";
  const ObservationFrame f = parse(j.dump());
  Config c = config_for(s);
  EXPECT_GT(offset_m(solve_one(f, c), s).norm(), 50.0);  // ~3.7" of Earth rotation
  c.dt_s = 0.25;
  EXPECT_LE(offset_m(solve_one(f, c), s).norm(), 1.0);
}

TEST(SolvePipeline, DeflectionAndLatitudeBiasMoveTheReportedFix) {
  const test::GeneratedSite s = site();
  std::mt19937_64 rng(2);
  const ObservationFrame f = parse(test::generate_log_line(s, kFrame, rng));
  Config c = config_for(s);
  const FixRecord plain = solve_one(f, c);
  ASSERT_LE(offset_m(plain, s).norm(), 1.0);
  c.xi_arcsec = 3.0;
  c.eta_arcsec = -4.0;
  c.dphi_rad = 2e-6;
  const FixRecord moved = solve_one(f, c);
  // phi = Phi - xi + dphi, lambda = Lambda - eta / cos(phi).
  EXPECT_NEAR((moved.lat_deg - plain.lat_deg) * 3600.0, -3.0 + 2e-6 * kArcsecPerRad, 1e-4);
  EXPECT_NEAR((moved.lon_deg - plain.lon_deg) * 3600.0,
              4.0 / std::cos(moved.lat_deg * kRadPerDeg), 1e-4);
}

TEST(SolvePipeline, InclinometerCalibrationIsApplied) {
  const test::GeneratedSite s = site();
  std::mt19937_64 rng(3);
  auto j = nlohmann::json::parse(test::generate_log_line(s, kFrame, rng));
  // A unit whose scale factors are 1.02 and 0.98 at 30 C with T_cal 20 C: raw = true / S.
  j["incl"]["x_deg"] = j["incl"]["x_deg"].get<double>() / 1.02;
  j["incl"]["y_deg"] = j["incl"]["y_deg"].get<double>() / 0.98;
  j["incl"]["temp_c"] = 20.0;
  const ObservationFrame f = parse(j.dump());
  Config c = config_for(s);
  EXPECT_GT(offset_m(solve_one(f, c), s).norm(), 100.0);
  c.incl.scale[0] = 1.02;
  c.incl.scale[1] = 0.98;
  EXPECT_LE(offset_m(solve_one(f, c), s).norm(), 1.0);
}

TEST(SolvePipeline, RecordsWithoutRaDecGoToTheLookupOrAreCounted) {
  const test::GeneratedSite s = site();
  std::mt19937_64 rng(4);
  auto j = nlohmann::json::parse(test::generate_log_line(s, kFrame, rng));
  std::map<std::uint32_t, astro::StarPlace> catalog;
  for (auto& st : j["stars"]) {
    catalog[st["id"].get<std::uint32_t>()] = astro::star_place_from_catalog_units(
        st["ra"], st["dec"], st["pmra"], st["pmdec"], st["plx"]);
    st.erase("ra");
    st.erase("dec");
  }
  const ObservationFrame f = parse(j.dump());
  const Config c = config_for(s);
  PipelineCounters counters;
  const FixRecord none = solve_one(f, c, {}, &counters);
  EXPECT_FALSE(none.valid);
  EXPECT_EQ(counters.stars_unidentified, 10);
  PipelineOptions o;
  int with_attitude = 0;
  o.lookup = [&](const StarLookupQuery& q) -> std::optional<astro::StarPlace> {
    if (q.s_inertial_approx) ++with_attitude;
    const auto it = catalog.find(*q.record->id);
    if (it == catalog.end()) return std::nullopt;
    return it->second;
  };
  const FixRecord fix = solve_one(f, c, o, &counters);
  EXPECT_LE(offset_m(fix, s).norm(), 1.0);
  EXPECT_EQ(counters.stars_unidentified, 0);
  EXPECT_EQ(with_attitude, 10);  // one pass, q_si given
}

TEST(SolvePipeline, DiurnalIterationMattersAtTheTenMetreLevel) {
  const test::GeneratedSite s = site();
  std::mt19937_64 rng(5);
  const ObservationFrame f = parse(test::generate_log_line(s, kFrame, rng));
  const Config c = config_for(s);
  PipelineOptions once;
  once.diurnal_iteration = false;
  const double e_once = offset_m(solve_one(f, c, once), s).norm();
  const double e_iter = offset_m(solve_one(f, c), s).norm();
  EXPECT_LE(e_iter, 1.0);
  EXPECT_GT(e_once, 3.0);  // the diurnal aberration (<= 0.32") left out
}

TEST(SolvePipeline, PoolsOfAnyNumberOfFramesKeepEveryStar) {
  const test::GeneratedSite s = site();
  std::mt19937_64 rng(6);
  std::vector<ObservationFrame> frames;
  for (int k = 0; k < 20; ++k) {
    test::GeneratedFrame fr = kFrame;
    fr.second = 10.0 + 0.5 * k;
    fr.heading_rad = 0.3 * k;
    frames.push_back(parse(test::generate_log_line(s, fr, rng)));
  }
  std::vector<const ObservationFrame*> ptrs;
  for (const auto& f : frames) ptrs.push_back(&f);
  const Config c = config_for(s);
  const std::span<const ObservationFrame* const> six(ptrs.data(), 6);
  const FixRecord a = solve_frames(six, c, {});
  ASSERT_TRUE(a.valid) << a.error;
  EXPECT_EQ(a.n_stars, 60);
  // Twenty frames (200 stars): beyond the firmware's 16-frame ring, still every star.
  const FixRecord all = solve_frames(ptrs, c, {});
  ASSERT_TRUE(all.valid) << all.error;
  EXPECT_EQ(all.n_frames, 20);
  EXPECT_EQ(all.n_stars, 200);
  EXPECT_LE(offset_m(all, s).norm(), 1.0);
  EXPECT_LT(all.sigma_geo_m, a.sigma_geo_m);
  EXPECT_NEAR(all.sigma_geo_m, a.sigma_geo_m * std::sqrt(6.0 / 20.0), 0.15 * a.sigma_geo_m);
}
