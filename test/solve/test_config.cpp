#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "host/config.hpp"

using namespace dss;
using namespace dss::host;

TEST(Config, EmptyObjectGivesTheDocumentedDefaults) {
  Config c;
  c.dt_s = 99.0;
  ASSERT_TRUE(parse_config("{}", c).ok);
  EXPECT_EQ(c.c_sa, Mat3::Identity());
  EXPECT_EQ(c.dt_s, 0.0);
  EXPECT_EQ(c.incl.t_cal_c, 20.0);
  EXPECT_EQ(c.atmosphere.pressure_hpa, 0.0);
  EXPECT_EQ(c.atmosphere.temp_c, 10.0);
  EXPECT_EQ(c.atmosphere.wavelength_um, 0.55);
  EXPECT_EQ(c.atmosphere.model, astro::RefractionModel::kRefco);
  EXPECT_NEAR(c.noise.sigma_star_rad, 7.2 * kRadPerArcsec, 1e-18);
  EXPECT_NEAR(c.noise.sigma_incl_rad, 3.6 * kRadPerArcsec, 1e-18);
  EXPECT_EQ(c.body, "earth");
}

TEST(Config, FieldsMapWithTheirUnitsAndCsaIsRowMajor) {
  Config c;
  const auto r = parse_config(R"({"c_sa": [[0,1,0],[-1,0,0],[0,0,1]],
      "deflection": {"xi_arcsec": 3, "eta_arcsec": -4},
      "calibration": {"r_x": [1e-4,0,0], "r_y": [0,2e-4,0], "dt_s": 0.02, "dphi_rad": 1e-5,
                      "S": [1.01, 0.99], "K_S": [1e-4, 2e-4], "K_Z": [3e-6, 4e-6], "T_cal_c": 25},
      "eop": {"dut1_s": -0.2, "xp_arcsec": 0.1, "yp_arcsec": 0.3, "dx_mas": 0.2, "dy_mas": -0.1},
      "atmosphere": {"pressure_hpa": 1000, "temp_c": 5, "rh": 0.5, "wavelength_um": 0.7,
                     "model": "bennett"},
      "noise": {"sigma_star_arcsec": 5, "sigma_incl_arcsec": 2},
      "unknown_field": {"kept": "ignored"}})", c);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(c.c_sa(0, 1), 1.0);   // row 0 = [0, 1, 0]
  EXPECT_EQ(c.c_sa(1, 0), -1.0);
  EXPECT_EQ(c.xi_arcsec, 3.0);
  EXPECT_EQ(c.eta_arcsec, -4.0);
  EXPECT_EQ(c.incl.r_y_rad.y(), 2e-4);
  EXPECT_EQ(c.dt_s, 0.02);
  EXPECT_EQ(c.dphi_rad, 1e-5);
  EXPECT_EQ(c.incl.scale[1], 0.99);
  EXPECT_EQ(c.incl.k_zero_rad_per_c[1], 4e-6);
  EXPECT_EQ(c.incl.t_cal_c, 25.0);
  EXPECT_EQ(c.eop.dut1_s, -0.2);
  EXPECT_NEAR(c.eop.yp_rad, 0.3 * kRadPerArcsec, 1e-20);
  EXPECT_NEAR(c.eop.dx_rad, 0.2e-3 * kRadPerArcsec, 1e-22);
  EXPECT_EQ(c.atmosphere.model, astro::RefractionModel::kBennett);
  EXPECT_NEAR(c.noise.sigma_star_rad, 5 * kRadPerArcsec, 1e-18);
}

TEST(Config, BadFieldsAreErrorsAndLeaveTheOutputAlone) {
  const char* bad[] = {
      R"({"c_sa": [[1,0,0],[0,1,0]]})",
      R"({"c_sa": [[2,0,0],[0,1,0],[0,0,1]]})",
      R"({"calibration": {"r_x": [0,0]}})",
      R"({"eop": {"xp_arcsec": "0.1"}})",
      R"({"atmosphere": {"pressure_hpa": -1}})",
      R"({"atmosphere": {"model": "saastamoinen"}})",
      R"({"body": "titan"})",
      R"({"body": "moon", "atmosphere": {"pressure_hpa": 5}})",
      R"({"height_m": 1e6})",
      R"({"noise": {"sigma_star_arcsec": -1}})",
      R"([1, 2])",
      R"({"eop": {)",
  };
  for (const char* text : bad) {
    Config c;
    c.dt_s = 42.0;
    const auto r = parse_config(text, c);
    EXPECT_FALSE(r.ok) << text;
    EXPECT_EQ(r.error.rfind("config: ", 0), 0u) << r.error;
    EXPECT_EQ(c.dt_s, 42.0);
  }
}

TEST(Config, BodiesAndHeight) {
  Config c;
  ASSERT_TRUE(parse_config(R"({"body": "mars", "height_m": 15000, "atmosphere": {"pressure_hpa": 7.5}})", c).ok);
  EXPECT_EQ(c.body_id, astro::BodyId::kMars);
  EXPECT_TRUE(c.body_in_file);
  ASSERT_TRUE(c.height_m.has_value());
  EXPECT_EQ(*c.height_m, 15000.0);
  Config m;
  ASSERT_TRUE(parse_config(R"({"body": "moon"})", m).ok);
  EXPECT_EQ(m.body_id, astro::BodyId::kMoon);
  EXPECT_FALSE(m.height_m.has_value());
}

TEST(Config, CalibrationOutsideTheFirmwareRangesIsRefusedWithTheFieldNamed) {
  struct Case { const char* text; const char* field; };
  const Case cases[] = {
      {R"({"calibration": {"T_cal_c": 1e308}})", "calibration.T_cal_c"},
      {R"({"calibration": {"S": [1.0, 3.0]}})", "calibration.S[1]"},
      {R"({"calibration": {"dt_s": 61}})", "calibration.dt_s"},
      {R"({"calibration": {"r_y": [0, 0, -0.3]}})", "calibration.r_y[2]"},
      {R"({"calibration": {"K_Z": [0.002, 0]}})", "calibration.K_Z[0]"},
  };
  for (const Case& c : cases) {
    Config cfg;
    const auto r = parse_config(c.text, cfg);
    EXPECT_FALSE(r.ok) << c.text;
    EXPECT_NE(r.error.find(c.field), std::string::npos) << r.error;
    EXPECT_NE(r.error.find("firmware's range"), std::string::npos) << r.error;
    // Only the firmware's own refusal test turns the check off.
    EXPECT_TRUE(parse_config(c.text, cfg, CalibrationRanges::kUnchecked).ok) << c.text;
  }
  Config cfg;  // the limits themselves are inside
  EXPECT_TRUE(parse_config(R"({"calibration": {"T_cal_c": 85, "dt_s": -60, "S": [0.5, 1.5]}})", cfg).ok);
}

namespace {

// A "calibration_cov" object as dss calibrate writes it, with `matrix` given row by row.
std::string cov_config(const dss::CalibrationCovMatrix& m, const std::string& names_override = "") {
  std::string names = "[";
  for (int i = 0; i < dss::kCalibrationParams; ++i)
    names += (i ? ",\"" : "\"") + std::string(dss::kCalibrationParamNames[static_cast<std::size_t>(i)]) + "\"";
  names += "]";
  std::string rows = "[";
  char buf[40];
  for (int r = 0; r < dss::kCalibrationParams; ++r) {
    rows += r ? ",[" : "[";
    for (int k = 0; k < dss::kCalibrationParams; ++k) {
      std::snprintf(buf, sizeof buf, "%s%.17g", k ? "," : "", m(r, k));
      rows += buf;
    }
    rows += "]";
  }
  rows += "]";
  return "{\"calibration_cov\": {\"names\": " + (names_override.empty() ? names : names_override) +
         ", \"matrix\": " + rows + "}}";
}

dss::CalibrationCovMatrix short_campaign_cov() {
  dss::CalibrationCovMatrix m = dss::CalibrationCovMatrix::Zero();
  for (int i = 0; i < dss::kCalibrationParams; ++i) m(i, i) = 1e-11;
  m(dss::kCalDt, dss::kCalDt) = 0.0025;        // (0.05 s)^2
  m(dss::kCalRx3, dss::kCalDt) = m(dss::kCalDt, dss::kCalRx3) = 0.5 * std::sqrt(1e-11 * 0.0025);
  m(dss::kCalSx, dss::kCalSx) = 1e-8;
  return m;
}

}  // namespace

TEST(Config, CalibrationCovarianceIsReadAndReachesThePipeline) {
  Config c;
  const auto r = parse_config(cov_config(short_campaign_cov()), c);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.warnings.empty());
  ASSERT_TRUE(c.calibration_cov.present);
  EXPECT_EQ(c.calibration_cov.p, short_campaign_cov());
  Config none;
  ASSERT_TRUE(parse_config("{}", none).ok);
  EXPECT_FALSE(none.calibration_cov.present);
}

TEST(Config, CalibrationCovarianceThatIsNoCovarianceIsRefusedWithTheReason) {
  Config c;
  auto error_of = [&](const std::string& text) {
    const auto r = parse_config(text, c);
    EXPECT_FALSE(r.ok);
    EXPECT_FALSE(c.calibration_cov.present);
    return r.error;
  };
  dss::CalibrationCovMatrix asym = short_campaign_cov();
  asym(dss::kCalRx3, dss::kCalDt) *= 1.5;
  EXPECT_NE(error_of(cov_config(asym)).find("not symmetric: (r_x3, dt_s)"), std::string::npos);
  dss::CalibrationCovMatrix indef = short_campaign_cov();
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (a != b) indef(a, b) = -0.6e-11;
  EXPECT_NE(error_of(cov_config(indef)).find("not positive semi-definite"), std::string::npos);
  // dphi's variance in arcsec^2 instead of rad^2: beyond the firmware's range, the units named.
  dss::CalibrationCovMatrix arcsec = short_campaign_cov();
  arcsec(dss::kCalDphi, dss::kCalDphi) = 1.0;
  const std::string units = error_of(cov_config(arcsec));
  EXPECT_NE(units.find("variance of dphi_rad"), std::string::npos) << units;
  EXPECT_NE(units.find("check the units"), std::string::npos);
  dss::CalibrationCovMatrix neg = short_campaign_cov();
  neg(dss::kCalSy, dss::kCalSy) = -1e-12;
  EXPECT_NE(error_of(cov_config(neg)).find("variance of S_y"), std::string::npos);
  // Names out of order, a short matrix, a missing matrix: the field is named.
  EXPECT_NE(error_of(cov_config(short_campaign_cov(), "[\"r_x1\"]")).find("calibration_cov.names must be"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"calibration_cov": {"names": [], "matrix": [[1]]}})").find("calibration_cov"),
            std::string::npos);
  std::string no_matrix = cov_config(short_campaign_cov());
  no_matrix = no_matrix.substr(0, no_matrix.find(", \"matrix\"")) + "}}";
  EXPECT_NE(error_of(no_matrix).find("needs \"matrix\""), std::string::npos);
  EXPECT_NE(error_of(R"({"calibration_cov": {"matrix": [[1]], "extra": 1}})").find("unknown key"),
            std::string::npos);
}
