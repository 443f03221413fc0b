// The log's campaign on every body (docs/bodies.md): the timing model's turn of the sky by
// omega dt must be the astronomy's own rotation of the body between two stamps (each reduced in
// full), so that a fitted dt means the same on Mars and the Moon as on the Earth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "astro/body.hpp"
#include "calib/campaign_from_log.hpp"
#include "calib/residual_model.hpp"
#include "host/config.hpp"

namespace dss::calib {
namespace {

// Two frames of the same three stars (ICRS places given in the log), `gap_s` apart.
std::string two_frames(double gap_s) {
  const char* stars =
      R"("stars": [{"v": [0, 0, 1], "ra": 101.2871, "dec": -16.7161},)"
      R"( {"v": [0, 0, 1], "ra": 279.2347, "dec": 38.7837},)"
      R"( {"v": [0, 0, 1], "ra": 213.9153, "dec": 19.1824}], "incl": {"x_deg": 0, "y_deg": 0}})";
  const int whole = static_cast<int>(gap_s);
  std::ostringstream log;
  log << R"({"t": "2024-03-01T02:00:00.000Z", )" << stars << "\n";
  log << R"({"t": "2024-03-01T02:00:)" << (whole < 10 ? "0" : "") << whole << R"(.000Z", )" << stars << "\n";
  return log.str();
}

double turn_error_rad(astro::BodyId id, double gap_s) {
  host::Config cfg;
  cfg.body_id = id;
  cfg.body = astro::body(id).name;
  std::istringstream log(two_frames(gap_s));
  LogCampaignOptions options;
  options.body = id;
  options.fast_path_max_s = 0.0;  // every frame its own full reduction
  Campaign c;
  LogCampaignStats stats;
  std::string error;
  const CalSite site{18.44 * kRadPerDeg, 77.45 * kRadPerDeg, 0.0};
  EXPECT_TRUE(campaign_from_log(log, cfg, site, options, c, stats, error)) << error;
  EXPECT_EQ(c.frames.size(), 2u);
  EXPECT_EQ(c.setup.rotation_rate_rad_per_s, astro::body(id).rotation_rate_rad_per_s);
  double worst = 0.0;
  for (std::size_t i = 0; i < c.frames[0].stars.size(); ++i) {
    const Vec3T<double> a = advance_about_cip_t(c.frames[0].stars[i].s_f, c.frames[0].cip_f,
                                                c.setup.rotation_rate_rad_per_s, gap_s);
    const Vec3 turned(a.v[0], a.v[1], a.v[2]);
    worst = std::fmax(worst, (turned - c.frames[1].stars[i].s_f).norm());
  }
  return worst;
}

TEST(CampaignBodies, TimingTurnIsTheBodysOwnRotation) {
  // Beyond the turn, a star's F_F direction drifts with the aberration and the pole (the Moon's
  // pole and W carry periodic libration terms); over 30 s that is below 1e-3 of the turn
  // itself. The Earth's rate on Mars would be 3e-2 of it off, on the Moon 27 times the turn.
  constexpr double kGapS = 30.0;
  for (astro::BodyId id : {astro::BodyId::kEarth, astro::BodyId::kMars, astro::BodyId::kMoon}) {
    const double turn = astro::body(id).rotation_rate_rad_per_s * kGapS;
    const double e = turn_error_rad(id, kGapS);
    EXPECT_LT(e, 1e-3 * turn) << astro::body(id).name;
    std::printf("%s: the timing turn over 30 s (%.3g rad) matches the reduction to %.2g rad\n",
                astro::body(id).name, turn, e);
  }
}

}  // namespace
}  // namespace dss::calib
