#include <gtest/gtest.h>

#include "calib/parameters.hpp"

using namespace dss::calib;

TEST(Parameters, NamesAndGroups) {
  ParamMask m{};
  std::string err;
  ASSERT_TRUE(parse_param_list("r_x1, dt_s,K_Z", m, err)) << err;
  EXPECT_TRUE(m[kRx1]);
  EXPECT_TRUE(m[kDt]);
  EXPECT_TRUE(m[kKZx]);
  EXPECT_TRUE(m[kKZy]);
  EXPECT_EQ(count_fitted(m), 4);
  ASSERT_TRUE(parse_param_list("S,K_S,r_x2,r_y1,r_x3,r_y3", m, err));
  EXPECT_EQ(m, level_unobservable_params());
  EXPECT_EQ(count_fitted(complement(m)), 6);
}

TEST(Parameters, BadListsAreRefusedAndLeaveTheMask) {
  ParamMask m = all_params();
  std::string err;
  EXPECT_FALSE(parse_param_list("r_x1,r_z1", m, err));
  EXPECT_NE(err.find("r_z1"), std::string::npos);
  EXPECT_FALSE(parse_param_list(" , ", m, err));
  EXPECT_EQ(m, all_params());
}

TEST(Parameters, ConversionToTheCoreCalibration) {
  CalibrationParams p;
  for (int j = 0; j < kNumParams; ++j) p.x[static_cast<std::size_t>(j)] = 0.1 * (j + 1);
  p.t_cal_c = 17.0;
  const auto back = CalibrationParams::from_inclinometer(p.inclinometer(), p.x[kDt], p.x[kDphi]);
  EXPECT_EQ(back.x, p.x);
  EXPECT_EQ(back.t_cal_c, 17.0);
  EXPECT_EQ(p.inclinometer().r_y_rad.z(), p.x[kRy3]);
  EXPECT_EQ(p.inclinometer().k_zero_rad_per_c[1], p.x[kKZy]);
}
