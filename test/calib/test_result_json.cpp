// The JSON output's contract: `calibration` exactly the docs/file-formats.md object, `sigma` the same
// structure, the metrics' names, and an svd with one row per singular value, one column per name.
#include <gtest/gtest.h>

#include <random>

#include "calib/report.hpp"
#include "calib/result_json.hpp"
#include "synthetic_campaign.hpp"

using namespace dss;
using namespace dss::calib;

TEST(ResultJson, ContractOfTheOutput) {
  std::mt19937_64 rng(21);
  synth::CampaignSpec spec;
  spec.truth = synth::typical_errors();
  const Campaign c = synth::make_campaign(spec, rng);
  CalibrationOptions o;
  std::string err;
  ASSERT_TRUE(parse_param_list("r_x,r_y,dt_s,dphi_rad,S,K_Z", o.fit, err)) << err;
  CalibrationResult r;
  ASSERT_TRUE(calibrate(c, CalibrationParams{}, o, r, err)) << err;
  const auto j = result_to_json(r);

  const std::vector<std::string> keys = {"r_x", "r_y", "dt_s", "dphi_rad", "S", "K_S", "K_Z", "T_cal_c"};
  for (const char* obj : {"calibration", "sigma"}) {
    ASSERT_TRUE(j.contains(obj));
    std::vector<std::string> got;
    for (const auto& [k, v] : j[obj].items()) got.push_back(k);
    EXPECT_EQ(got, keys) << obj;
    EXPECT_EQ(j[obj]["r_x"].size(), 3u);
    EXPECT_EQ(j[obj]["K_Z"].size(), 2u);
  }
  EXPECT_DOUBLE_EQ(j["calibration"]["r_y"][2].get<double>(), r.fitted.x[kRy3]);
  EXPECT_DOUBLE_EQ(j["calibration"]["S"][0].get<double>(), r.fitted.x[kSx]);
  EXPECT_DOUBLE_EQ(j["calibration"]["T_cal_c"].get<double>(), 20.0);
  EXPECT_EQ(j["sigma"]["K_S"][0].get<double>(), 0.0);  // not fitted
  EXPECT_GT(j["sigma"]["K_Z"][1].get<double>(), 0.0);
  for (const char* when : {"before", "after"}) {
    for (const char* k : {"rms_residual_arcsec", "sigma_w_m", "sigma_b_m", "sigma_T_m"}) {
      EXPECT_TRUE(j["metrics"][when].contains(k)) << when << " " << k;
    }
  }
  EXPECT_LT(j["metrics"]["after"]["sigma_T_m"].get<double>(),
            j["metrics"]["before"]["sigma_T_m"].get<double>());
  const auto& svd = j["svd"];
  ASSERT_EQ(svd["names"].size(), 12u);
  EXPECT_EQ(svd["names"][0], "r_x1");
  EXPECT_EQ(svd["names"][11], "K_Z_y");
  ASSERT_EQ(svd["singular_values"].size(), 12u);
  ASSERT_EQ(svd["vt"].size(), 12u);
  for (const auto& row : svd["vt"]) EXPECT_EQ(row.size(), 12u);
  for (std::size_t k = 1; k < 12; ++k) {
    EXPECT_LE(svd["singular_values"][k].get<double>(), svd["singular_values"][k - 1].get<double>());
  }
  // The report names every parameter and flags held ones.
  const std::string rep = format_report(r);
  for (auto n : kParamNames) EXPECT_NE(rep.find(std::string(n)), std::string::npos) << n;
  EXPECT_NE(rep.find("(held)"), std::string::npos);
  EXPECT_NE(rep.find("correlation"), std::string::npos);
}

TEST(ResultJson, CovarianceAndTheFreeSite) {
  std::mt19937_64 rng(22);
  synth::CampaignSpec spec;
  spec.truth = synth::typical_errors();
  Campaign c = synth::make_campaign(spec, rng);
  ASSERT_TRUE(estimate_site(c, CalibrationParams{}, c.site));
  CalibrationOptions o;
  o.fit_site = true;
  CalibrationResult r;
  std::string err;
  ASSERT_TRUE(calibrate(c, CalibrationParams{}, o, r, err)) << err;
  const auto j = result_to_json(r);
  // The covariance over the fitted columns: 12 parameters and the site; its diagonal is sigma^2.
  ASSERT_EQ(j["covariance"]["names"].size(), 14u);
  EXPECT_EQ(j["covariance"]["names"][13], "site_lon");
  ASSERT_EQ(j["covariance"]["matrix"].size(), 14u);
  EXPECT_DOUBLE_EQ(j["covariance"]["matrix"][0][0].get<double>(), r.sigma[kRx1] * r.sigma[kRx1]);
  EXPECT_EQ(j["covariance"]["matrix"][2][5], j["covariance"]["matrix"][5][2]);
  ASSERT_TRUE(j.contains("site"));
  std::vector<std::string> got;
  for (const auto& [k, v] : j["site"].items()) got.push_back(k);
  EXPECT_EQ(std::vector<std::string>(got.begin(), got.begin() + 4),
            (std::vector<std::string>{"lat_deg", "lon_deg", "h_m", "cov_north_east_m2"}));
  EXPECT_TRUE(j["metrics"]["after"]["sigma_T_m"].is_null());
  EXPECT_TRUE(j["metrics"]["after"].contains("sigma_T_undefined"));
  const std::string rep = format_report(r);
  EXPECT_NE(rep.find("site (fitted, no truth)"), std::string::npos);
  EXPECT_NE(rep.find("UNOBSERVABLE without a known site"), std::string::npos);
}
