// The shared options of the dss subcommands (app/tools/shared_options.hpp): one site parser for
// --site, the noise range taken from the protocol's table, the body and epoch checks.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "protocol/settings.hpp"
#include "tools/shared_options.hpp"

namespace dss::tools {
namespace {

// Parses argv (without the program name) into `app`; returns CLI11's exit code (0: parsed).
int parse(CLI::App& app, std::vector<std::string> args) {
  std::vector<char*> argv{const_cast<char*>("test")};
  for (std::string& a : args) argv.push_back(a.data());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    return e.get_exit_code();
  }
  return 0;
}

TEST(SharedOptions, SiteTextTakesTwoOrThreeFieldsAsTheCommandAllows) {
  std::string error;
  Site s;
  ASSERT_TRUE(parse_site_text("-31.5,115.8", SiteHeight::kOptional, s, error)) << error;
  EXPECT_DOUBLE_EQ(s.lat_deg, -31.5);
  EXPECT_DOUBLE_EQ(s.lon_deg, 115.8);
  EXPECT_DOUBLE_EQ(s.h_m, defaults::kSiteHeightM);  // height left at its default
  ASSERT_TRUE(parse_site_text("10,20,30", SiteHeight::kOptional, s, error)) << error;
  EXPECT_DOUBLE_EQ(s.h_m, 30.0);

  Site untouched;
  EXPECT_FALSE(parse_site_text("10,20", SiteHeight::kRequired, untouched, error));
  EXPECT_NE(error.find("3 fields"), std::string::npos) << error;
  EXPECT_FALSE(parse_site_text("10,20,30", SiteHeight::kNone, untouched, error));
  EXPECT_NE(error.find("no height"), std::string::npos) << error;
  EXPECT_FALSE(parse_site_text("10,20,30,5", SiteHeight::kRequired, untouched, error));
  EXPECT_FALSE(parse_site_text("10,20,", SiteHeight::kOptional, untouched, error));
  EXPECT_FALSE(parse_site_text("10,abc", SiteHeight::kOptional, untouched, error));
  EXPECT_NE(error.find("'abc'"), std::string::npos) << error;
  EXPECT_FALSE(parse_site_text("nan,0", SiteHeight::kOptional, untouched, error));
  EXPECT_DOUBLE_EQ(untouched.lat_deg, defaults::kSiteLatDeg);
}

TEST(SharedOptions, SiteRangesAreTheOptionsRanges) {
  std::string error;
  Site s;
  EXPECT_TRUE(parse_site_text("89.9,180,100000", SiteHeight::kOptional, s, error)) << error;
  EXPECT_TRUE(parse_site_text("-89.9,-180,-12000", SiteHeight::kOptional, s, error)) << error;
  EXPECT_FALSE(parse_site_text("89.95,0", SiteHeight::kOptional, s, error));
  EXPECT_NE(error.find("latitude"), std::string::npos) << error;
  EXPECT_FALSE(parse_site_text("0,180.5", SiteHeight::kOptional, s, error));
  EXPECT_NE(error.find("longitude"), std::string::npos) << error;
  EXPECT_FALSE(parse_site_text("0,0,-12001", SiteHeight::kOptional, s, error));
  EXPECT_NE(error.find("height"), std::string::npos) << error;

  CLI::App app;
  SiteOptions site(app, SiteHeight::kOptional, SiteNeed::kDefaulted);
  EXPECT_NE(parse(app, {"--lat-deg", "89.95"}), 0);  // the same limit on the separate option
}

TEST(SharedOptions, SiteOneValueOrSeparateOptionsNotBoth) {
  {
    CLI::App app;
    SiteOptions site(app, SiteHeight::kOptional, SiteNeed::kDefaulted);
    ASSERT_EQ(parse(app, {"--site", "12.5,-7,300"}), 0);
    std::string error;
    ASSERT_TRUE(site.resolve(error)) << error;
    EXPECT_DOUBLE_EQ(site.site.lat_deg, 12.5);
    EXPECT_DOUBLE_EQ(site.site.lon_deg, -7.0);
    EXPECT_DOUBLE_EQ(site.site.h_m, 300.0);
  }
  {
    CLI::App app;
    SiteOptions site(app, SiteHeight::kOptional, SiteNeed::kDefaulted);
    ASSERT_EQ(parse(app, {"--lat-deg", "12.5", "--height-m", "40"}), 0);
    std::string error;
    ASSERT_TRUE(site.resolve(error)) << error;
    EXPECT_DOUBLE_EQ(site.site.lat_deg, 12.5);
    EXPECT_DOUBLE_EQ(site.site.lon_deg, defaults::kSiteLonDeg);
    EXPECT_DOUBLE_EQ(site.site.h_m, 40.0);
  }
  {
    CLI::App app;
    SiteOptions site(app, SiteHeight::kOptional, SiteNeed::kDefaulted);
    EXPECT_NE(parse(app, {"--site", "1,2", "--lat-deg", "3"}), 0);
  }
  {
    CLI::App app;
    SiteOptions site(app, SiteHeight::kRequired, SiteNeed::kRequired);
    ASSERT_EQ(parse(app, {"--lat-deg", "1", "--lon-deg", "2"}), 0);
    std::string error;
    EXPECT_FALSE(site.resolve(error));
    EXPECT_NE(error.find("site is required"), std::string::npos) << error;
  }
}

TEST(SharedOptions, NoiseRangeIsTheProtocolsUpperBoundAndZeroForNoiseFree) {
  protocol::Settings s;
  s.noise.sigma_star_arcsec = 600.0;
  s.noise.sigma_incl_arcsec = 0.01;
  EXPECT_TRUE(protocol::settings_valid(s));
  const NoiseRangeArcsec r = noise_range_arcsec();
  EXPECT_DOUBLE_EQ(r.max, 600.0);
  EXPECT_DOUBLE_EQ(r.min, 0.0);
  EXPECT_DOUBLE_EQ(r.firmware_min, 0.01);
  s.noise.sigma_star_arcsec = r.max * 1.001;
  EXPECT_FALSE(protocol::settings_valid(s));  // the CLI's maximum is the firmware's

  CLI::App app;
  Noise noise;
  add_noise_options(app, noise);
  EXPECT_EQ(parse(app, {"--sigma-star-arcsec", "0", "--sigma-incl-arcsec", "600"}), 0);
  EXPECT_EQ(noise.star->count(), 1u);
  CLI::App too_big;
  Noise n2;
  add_noise_options(too_big, n2);
  EXPECT_NE(parse(too_big, {"--sigma-incl-arcsec", "600.5"}), 0);
  EXPECT_DOUBLE_EQ(n2.sigma_star_arcsec, defaults::kSigmaStarArcsec);
}

TEST(SharedOptions, BodyIsEarthAndOthersAreUsageErrorsNamingTheKnownBodies) {
  CLI::App app;
  std::string body;
  add_body_option(app, body);
  EXPECT_EQ(body, "earth");
  EXPECT_EQ(parse(app, {"--body", "earth"}), 0);
  CLI::App other;
  std::string b2;
  add_body_option(other, b2);
  try {
    std::vector<std::string> args{"test", "--body", "mars"};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    other.parse(static_cast<int>(argv.size()), argv.data());
    FAIL() << "--body mars accepted";
  } catch (const CLI::ValidationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown body 'mars'"), std::string::npos) << what;
    EXPECT_NE(what.find("known: earth"), std::string::npos) << what;
  }
}

TEST(SharedOptions, EpochDefaultsToTheSharedEpochAndRefusesNonUtcText) {
  CLI::App app;
  Epoch epoch;
  add_epoch_option(app, epoch, "--start");
  EXPECT_EQ(epoch.utc.t_utc_us, defaults::kEpochUtcUs);
  EXPECT_EQ(epoch.text, "2021-06-01T04:12:00.000Z");
  ASSERT_EQ(parse(app, {"--start", "2016-12-31T23:59:60.5Z"}), 0);
  EXPECT_TRUE(epoch.utc.leap_second);
  EXPECT_EQ(epoch.utc.t_utc_us, 1483228799500000);
  CLI::App bad;
  Epoch e2;
  add_epoch_option(bad, e2);
  EXPECT_NE(parse(bad, {"--epoch", "yesterday"}), 0);
  EXPECT_EQ(e2.utc.t_utc_us, defaults::kEpochUtcUs);
}

}  // namespace
}  // namespace dss::tools
