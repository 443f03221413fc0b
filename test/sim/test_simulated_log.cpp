// Simulated frames written as observation log lines read back by the project's log parser
// with every field intact, and the truth file's shape.
#include <gtest/gtest.h>

#include <cmath>

#include "host/observation_log.hpp"
#include "host/simulated_log.hpp"
#include "sim/catalog_sky.hpp"
#include "sim/scene_simulator.hpp"

using namespace dss;

TEST(SimulatedLog, LinesParseWithTheLogParser) {
  static const sim::StarListSky sky = sim::make_catalog_sky(9.0);
  sim::SceneConfig config;
  config.sigma_star_rad = 7.2 * kRadPerArcsec;
  config.sigma_incl_rad = 3.6 * kRadPerArcsec;
  config.temp_start_c = 17.25;
  const sim::SceneSimulator simulator(config, sky);
  sim::Xoshiro256pp rng(2);
  for (int k = 0; k < 20; ++k) {
    const astro::UtcTime t{1622520720LL * 1000000LL + 250000LL * k, false};
    sim::SimulatedFrame f;
    ASSERT_EQ(simulator.frame(t, 0.25 * k, {0.3 * k, {0.01, 0.02}}, k / 5, rng, f), Status::kOk);
    for (const bool ids_only : {false, true}) {
      const std::string line = host::simulated_frame_json(f, ids_only).dump();
      const host::LogLineResult r = host::parse_observation_line(line, k + 1);
      ASSERT_TRUE(r.frame) << r.error << "\n" << line;
      const host::ObservationFrame& p = *r.frame;
      EXPECT_EQ(p.utc.t_utc_us, t.t_utc_us);
      ASSERT_EQ(p.stars.size(), f.stars.size());
      for (std::size_t i = 0; i < f.stars.size(); ++i) {
        EXPECT_EQ(*p.stars[i].id, f.stars[i].id);
        EXPECT_LT((p.stars[i].v_s - f.stars[i].v_s).norm(), 1e-15);
        EXPECT_EQ(p.stars[i].ra_deg.has_value(), !ids_only);
        if (!ids_only) {
          EXPECT_EQ(*p.stars[i].ra_deg, f.stars[i].ra_deg);
          EXPECT_EQ(*p.stars[i].dec_deg, f.stars[i].dec_deg);
          EXPECT_EQ(*p.stars[i].pmra_mas_per_yr, f.stars[i].pmra_mas_per_yr);
          EXPECT_EQ(*p.stars[i].plx_mas, f.stars[i].plx_mas);
        }
      }
      ASSERT_TRUE(p.incl);
      EXPECT_NEAR(p.incl->x_deg, f.incl.x_rad * kDegPerRad, 1e-15);
      EXPECT_NEAR(p.incl->y_deg, f.incl.y_rad * kDegPerRad, 1e-15);
      EXPECT_EQ(*p.incl->temp_c, 17.25);
      ASSERT_TRUE(p.q_si);
      EXPECT_LT(std::fabs(std::fabs(p.q_si->dot(f.q_si)) - 1.0), 1e-15);
      EXPECT_EQ(*p.orientation, k / 5);
    }
  }
}

TEST(SimulatedLog, TruthFileHasTheStatedFields) {
  sim::SextantCalibration cal;
  cal.dt_s = 0.5;
  cal.incl.scale[1] = 1.01;
  const auto j = host::truth_json(10.5, -20.25, 300.0, cal);
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"lat_deg", "lon_deg", "h_m", "calibration"}));
  const auto& c = j["calibration"];
  for (const char* k : {"r_x", "r_y", "dt_s", "dphi_rad", "S", "K_S", "K_Z", "T_cal_c"}) {
    EXPECT_TRUE(c.contains(k)) << k;
  }
  EXPECT_EQ(c["dt_s"], 0.5);
  EXPECT_EQ(c["S"][1], 1.01);
  EXPECT_EQ(c["r_x"].size(), 3u);
}
