// `dss solve` on Mars and the Moon (docs/bodies.md), on logs synthesized by an independent chain
// (body_log_generator: astronomy-engine's rotation and states, ERFA's primitives): no noise,
// tilts up to 10 deg, every fix within 1 m; Mars's CO2 atmosphere (7.5 hPa, -60 C) at 40 deg
// of tilt within 2 m. Mars fixes carry the planetographic latitude, MSD and LMST.
#include <erfa.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include "body_log_generator.hpp"
#include "core/rotations.hpp"
#include "run_tool.hpp"

using namespace dss;

namespace {

const nlohmann::json& fixtures() {
  static const nlohmann::json j = [] {
    std::ifstream in(DSS_TEST_DATA "/bodies/astronomy_engine.json");
    return nlohmann::json::parse(in);
  }();
  return j;
}

struct NamedSite {
  const char* name;
  double lat_deg, lon_deg, h_m;  // planetocentric, east
};
constexpr NamedSite kMarsSites[] = {{"Jezero", 18.38, 77.58, -2600.0},
                                    {"Gale", -5.40, 137.80, -4500.0},
                                    {"Elysium (InSight)", 4.50, 135.62, -2600.0},
                                    {"Meridiani", -1.95, -5.53, -1400.0},
                                    {"Olympus Mons flank", 18.65, -133.80, 15000.0}};
constexpr NamedSite kMoonSites[] = {{"Tranquillitatis (Apollo 11)", 0.674, 23.473, -1900.0},
                                    {"Taurus-Littrow (Apollo 17)", 20.19, 30.77, -2600.0},
                                    {"Shackleton rim", -89.20, 130.0, 1000.0}};

test::BodySite make_site(const char* body, const NamedSite& s, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  test::BodySite site;
  site.body = body;
  const bool mars = std::string(body) == "mars";
  site.a_m = mars ? 3396190.0 : 1737400.0;
  site.b_m = mars ? 3376200.0 : 1737400.0;
  site.lat_centric_rad = s.lat_deg * ERFA_DD2R;
  site.lon_rad = s.lon_deg * ERFA_DD2R;
  site.h_m = s.h_m;
  site.c_sa = rotation_from_vector(Vec3(0.01 * u(rng), 0.01 * u(rng), 0.5 * kPi));
  return site;
}

std::vector<test::BodyFrame> frames(std::mt19937_64& rng, double max_tilt_deg) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  std::vector<test::BodyFrame> out;
  for (int k = 0; k < 4; ++k) {
    test::BodyFrame f;
    f.offset_s = 10.0 + 0.5 * k;
    const double tilt = max_tilt_deg * ERFA_DD2R * (k == 0 ? 1.0 : std::sqrt(u01(rng)));
    const double dir = kPi * u(rng);
    f.beta_rad = tilt * std::cos(dir);
    f.gamma_rad = tilt * std::sin(dir);
    f.heading_rad = kPi * u(rng);
    f.orientation = k / 2;
    out.push_back(f);
  }
  return out;
}

// Horizontal error (m) from the planetocentric latitudes and longitudes at the site's radius.
double error_m(const nlohmann::json& fix, const test::BodySite& site) {
  const double r = site.a_m;  // within 0.6 % of the local radius: the error is < 1 m anyway
  const double dlat = fix["lat_deg"].get<double>() * ERFA_DD2R - site.lat_centric_rad;
  const double dlon = std::remainder(fix["lon_deg"].get<double>() * ERFA_DD2R - site.lon_rad, 2 * kPi);
  return r * std::hypot(dlat, dlon * std::cos(site.lat_centric_rad));
}

// MSD of a UTC string by ERFA's time scales and the Mars24 formula.
double msd_of(const std::string& t) {
  int y, mo, d, h, mi;
  double s;
  std::sscanf(t.c_str(), "%d-%d-%dT%d:%d:%lfZ", &y, &mo, &d, &h, &mi, &s);
  double u1, u2, a1, a2, t1, t2;
  eraDtf2d("UTC", y, mo, d, h, mi, s, &u1, &u2);
  eraUtctai(u1, u2, &a1, &a2);
  eraTaitt(a1, a2, &t1, &t2);
  return ((t1 - 2451549.5) + t2) / 1.0274912517 + 44796.0 - 0.0009626;
}

double run_site(const test::BodySite& site, const test::BodyEpoch& epoch,
                const std::vector<test::BodyFrame>& fr, std::mt19937_64& rng, double limit_m,
                const char* name) {
  test::ScratchDir dir("dss_bodies");
  std::string log;
  for (const auto& f : fr) log += test::generate_body_log_line(site, epoch, f, rng) + "\n";
  const std::string log_path = dir.write("log.jsonl", log);
  const std::string cfg_path = dir.write("config.json", test::generate_body_config(site));
  const test::ToolRun run = test::run_dss("solve --config " + cfg_path + " --log " + log_path);
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
  EXPECT_EQ(run.lines.size(), fr.size()) << run.stderr_text;
  double worst = 0.0;
  for (const auto& fix : run.lines) {
    EXPECT_TRUE(fix["valid"].get<bool>()) << name << ": " << fix.dump();
    if (!fix["valid"].get<bool>()) continue;
    EXPECT_EQ(fix["n_stars"].get<int>(), 10);
    const double e = error_m(fix, site);
    worst = std::max(worst, e);
    EXPECT_LE(e, limit_m) << name << ": " << fix.dump();
    if (site.body == "mars") {
      ASSERT_TRUE(fix.contains("lat_planetographic_deg") && fix.contains("msd") && fix.contains("lmst_h"));
      EXPECT_NEAR(fix["lat_planetographic_deg"].get<double>(), test::planetographic_of(site) * ERFA_DR2D,
                  limit_m / site.a_m * ERFA_DR2D);
      const double msd = msd_of(fix["t"].get<std::string>());
      EXPECT_NEAR(fix["msd"].get<double>(), msd, 1e-8);
      const double lmst = std::fmod(24.0 * (msd - std::floor(msd)) + site.lon_rad * ERFA_DR2D / 15.0 + 48.0, 24.0);
      EXPECT_NEAR(fix["lmst_h"].get<double>(), lmst, 1e-6);
    } else {
      EXPECT_FALSE(fix.contains("msd"));
    }
  }
  const test::ToolRun pooled = test::run_dss("solve --config " + cfg_path + " --log " + log_path + " --batch 4");
  EXPECT_EQ(pooled.lines.size(), 1u) << pooled.stderr_text;
  for (const auto& fix : pooled.lines) {
    EXPECT_TRUE(fix["valid"].get<bool>()) << fix.dump();
    if (fix["valid"].get<bool>()) EXPECT_LE(error_m(fix, site), limit_m) << name << " pooled: " << fix.dump();
  }
  std::printf("  %-28s worst %.3f m\n", name, worst);
  return worst;
}

}  // namespace

TEST(SolveBodies, MarsSitesWithinOneMetre) {
  std::mt19937_64 rng(11);
  const auto& epochs = fixtures()["mars"]["epochs"];
  ASSERT_GE(epochs.size(), std::size(kMarsSites));
  double worst = 0.0;
  for (std::size_t k = 0; k < std::size(kMarsSites); ++k) {
    const test::BodySite site = make_site("mars", kMarsSites[k], rng);
    worst = std::max(worst, run_site(site, test::body_epoch_from_fixture(epochs[k]), frames(rng, 10.0),
                                     rng, 1.0, kMarsSites[k].name));
  }
  std::printf("dss solve on Mars, airless, tilt <= 10 deg: worst %.3f m\n", worst);
}

TEST(SolveBodies, MoonSitesWithinOneMetre) {
  std::mt19937_64 rng(12);
  const auto& epochs = fixtures()["moon"]["epochs"];
  ASSERT_GE(epochs.size(), std::size(kMoonSites));
  double worst = 0.0;
  for (std::size_t k = 0; k < std::size(kMoonSites); ++k) {
    const test::BodySite site = make_site("moon", kMoonSites[k], rng);
    worst = std::max(worst, run_site(site, test::body_epoch_from_fixture(epochs[k]), frames(rng, 10.0),
                                     rng, 1.0, kMoonSites[k].name));
  }
  std::printf("dss solve on the Moon, tilt <= 10 deg: worst %.3f m\n", worst);
}

TEST(SolveBodies, MarsCo2AtmosphereAtFortyDegreesOfTiltWithinTwoMetres) {
  std::mt19937_64 rng(13);
  const auto& epochs = fixtures()["mars"]["epochs"];
  double worst = 0.0;
  for (std::size_t k : {std::size_t{1}, std::size_t{4}}) {
    test::BodySite site = make_site("mars", kMarsSites[k], rng);
    site.pressure_hpa = 7.5;
    site.temp_c = -60.0;
    worst = std::max(worst, run_site(site, test::body_epoch_from_fixture(epochs[k == 1 ? 4 : 0]),
                                     frames(rng, 40.0), rng, 2.0, kMarsSites[k].name));
  }
  std::printf("dss solve on Mars at 7.5 hPa, -60 C, tilt 40 deg: worst %.3f m\n", worst);
}

TEST(SolveBodies, LunarAtmosphereIsAConfigurationError) {
  test::ScratchDir dir("dss_bodies_air");
  const std::string cfg = dir.write("config.json", R"({"body": "moon", "atmosphere": {"pressure_hpa": 1}})");
  const std::string log = dir.write("log.jsonl", "");
  const test::ToolRun run = test::run_dss("solve --config " + cfg + " --log " + log);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.stderr_text.find("no atmosphere"), std::string::npos) << run.stderr_text;
}

TEST(SolveBodies, BodyOptionContradictingTheConfigurationIsRefused) {
  test::ScratchDir dir("dss_bodies_cli");
  const std::string cfg = dir.write("config.json", R"({"body": "mars"})");
  const std::string log = dir.write("log.jsonl", "");
  const test::ToolRun run = test::run_dss("solve --config " + cfg + " --log " + log + " --body moon");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.stderr_text.find("contradicts"), std::string::npos) << run.stderr_text;
}
