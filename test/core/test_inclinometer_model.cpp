#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/inclinometer_model.hpp"
#include "core/rotations.hpp"

using namespace dss;

TEST(InclinometerModel, LevelReadsDown) {
  Vec3 g;
  ASSERT_EQ(gravity_a_from_angles(0.0, 0.0, g), Status::kOk);
  EXPECT_NEAR((g - Vec3(0, 0, -1)).norm(), 0.0, 1e-15);
}

TEST(InclinometerModel, Equation8HandValues) {
  const double tx = 10.0 * kRadPerDeg, ty = -4.0 * kRadPerDeg;
  Vec3 g;
  ASSERT_EQ(gravity_a_from_angles(tx, ty, g), Status::kOk);
  const Vec3 expect(std::cos(tx) * std::sin(ty), -std::cos(ty) * std::sin(tx),
                    -std::cos(tx) * std::cos(ty));
  EXPECT_NEAR((g - expect.normalized()).norm(), 0.0, 1e-15);
  // eq. 8 is already of unit norm only to first order; eq. 6 normalises.
  double bx = 0, by = 0;
  angles_from_gravity_a(g, bx, by);
  EXPECT_NEAR(bx, tx, 1e-15);
  EXPECT_NEAR(by, ty, 1e-15);
}

TEST(InclinometerModel, TiltAnglesReproduceGravity) {
  Vec3 g;
  ASSERT_EQ(gravity_a_from_angles(0.2, -0.1, g), Status::kOk);
  const TiltAngles t = tilt_from_gravity_a(g);
  EXPECT_NEAR((c_al_from_tilt(t) * Vec3(0, 0, -1) - g).norm(), 0.0, 1e-15);
  EXPECT_NEAR(t.beta_rad, std::asin(g.x()), 1e-15);
  EXPECT_NEAR(std::tan(t.gamma_rad), g.y() / g.z(), 1e-14);
}

TEST(InclinometerModel, TemperatureCorrectionEquation56) {
  // S = 1.01, K_S = 1e-3 /C, K_Z = 2e-5 rad/C, T - T_cal = 5 C: theta^ = 1.01 * 0.1 * 1.005 + 1e-4.
  EXPECT_NEAR(temperature_corrected_angle(0.1, 25.0, 1.01, 1e-3, 2e-5, 20.0),
              1.01 * 0.1 * 1.005 + 1e-4, 1e-16);
  InclinometerCalibration cal;
  cal.scale[0] = 1.01;
  cal.k_scale_per_c[0] = 1e-3;
  cal.k_zero_rad_per_c[0] = 2e-5;
  Vec3 g, expect;
  ASSERT_EQ(gravity_a_from_reading({0.1, 0.0, 25.0}, cal, g), Status::kOk);
  ASSERT_EQ(gravity_a_from_angles(1.01 * 0.1 * 1.005 + 1e-4, 0.0, expect), Status::kOk);
  EXPECT_NEAR((g - expect).norm(), 0.0, 1e-15);
}

TEST(InclinometerModel, MisalignmentAboutMeasurementAxisIsABias) {
  // The x sub-sensor measures rotation about x: a misalignment r_x = [d, 0, 0] acts as a bias of
  // d on theta_x (paper §3.2.1: "any measurement bias ... is equivalent to the mounting error").
  const double d = 1e-3;
  InclinometerCalibration cal;
  cal.r_x_rad = Vec3(d, 0, 0);
  Vec3 g, expect;
  ASSERT_EQ(gravity_a_from_reading({0.05, 0.02, 20.0}, cal, g), Status::kOk);
  // n^ = C(r) n(theta) = R1(d) n(theta) = n(theta + d) for n_x = [0, cos, -sin].
  ASSERT_EQ(gravity_a_from_angles(0.05 + d, 0.02, expect), Status::kOk);
  EXPECT_NEAR((g - expect).norm(), 0.0, 1e-15);
  // Same for y about y, with n_y = [cos, 0, sin] and R2.
  InclinometerCalibration cal_y;
  cal_y.r_y_rad = Vec3(0, d, 0);
  ASSERT_EQ(gravity_a_from_reading({0.05, 0.02, 20.0}, cal_y, g), Status::kOk);
  ASSERT_EQ(gravity_a_from_angles(0.05, 0.02 + d, expect), Status::kOk);
  EXPECT_NEAR((g - expect).norm(), 0.0, 1e-15);
}

TEST(InclinometerModel, BadInputGivesErrorAndNoOutput) {
  const Vec3 sentinel(7, 7, 7);
  Vec3 g = sentinel;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(gravity_a_from_angles(nan, 0.0, g), Status::kInvalidInput);
  EXPECT_EQ(gravity_a_from_angles(0.0, 1.58, g), Status::kInvalidInput);
  EXPECT_EQ(gravity_a_from_angles(-kPi / 2, 0.0, g), Status::kInvalidInput);
  EXPECT_EQ(gravity_a_from_angles(std::numeric_limits<double>::infinity(), 0.0, g),
            Status::kInvalidInput);
  EXPECT_EQ(gravity_a_from_reading({0.0, 0.0, nan}, InclinometerCalibration{}, g),
            Status::kInvalidInput);
  EXPECT_EQ(g, sentinel);
}
