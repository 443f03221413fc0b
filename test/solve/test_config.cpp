#include <gtest/gtest.h>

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
