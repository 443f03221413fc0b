#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "firmware/inclinometer_history.hpp"
#include "firmware/motion_detector.hpp"

using namespace dss;
using namespace dss::firmware;

namespace {

// 5 Hz inclinometer and 2 Hz tracker for `seconds`, from t0; tilt rate and attitude rate given.
void feed(MotionDetector& m, std::uint64_t t0_us, double seconds, double tilt_noise_rad,
          double tilt_rate_rad_per_s, double att_rate_rad_per_s, std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  for (std::uint64_t t = 0; t < static_cast<std::uint64_t>(seconds * 1e6); t += 100000) {
    const double ts = static_cast<double>(t0_us + t) * 1e-6;
    if (t % 200000 == 0)
      m.add_inclinometer(t0_us + t, tilt_rate_rad_per_s * ts + tilt_noise_rad * n01(rng),
                         tilt_noise_rad * n01(rng));
    if (t % 500000 == 0) {
      const Quat q(Eigen::AngleAxisd(att_rate_rad_per_s * ts, Vec3::UnitZ()));
      m.add_attitude(t0_us + t, static_cast<std::int64_t>(t0_us + t), q);
    }
  }
}

}  // namespace

TEST(MotionDetector, StationaryWithSensorNoiseIsNotMoving) {
  MotionDetector m;
  std::mt19937_64 rng(1);
  // 3.6" inclinometer noise, the Earth's rotation seen by the tracker (15"/s).
  feed(m, 0, 20.0, 3.6 * kRadPerArcsec, 0.0, 15.0 * kRadPerArcsec, rng);
  EXPECT_FALSE(m.moving_or_settling(20'000'000));
}

TEST(MotionDetector, InclinometerMotionThenSettling) {
  MotionDetector m;
  MotionLimits l;
  l.settle_us = 2'000'000;
  m.set_limits(l);
  std::mt19937_64 rng(2);
  feed(m, 0, 5.0, 3.6 * kRadPerArcsec, 0.0, 0.0, rng);
  EXPECT_FALSE(m.moving(5'000'000));
  feed(m, 5'000'000, 2.0, 3.6 * kRadPerArcsec, 0.5 * kRadPerDeg, 0.0, rng);  // tilting 0.5 deg/s
  EXPECT_TRUE(m.moving(7'000'000));
  // Still again: the scatter window empties of the motion, then settle_us must pass.
  feed(m, 7'000'000, 1.8, 3.6 * kRadPerArcsec, 0.0, 0.0, rng);
  EXPECT_TRUE(m.moving_or_settling(8'800'000));
  feed(m, 8'800'000, 6.0, 3.6 * kRadPerArcsec, 0.0, 0.0, rng);
  EXPECT_FALSE(m.moving_or_settling(14'800'000));
}

TEST(MotionDetector, TrackerAttitudeRate) {
  MotionDetector m;
  std::mt19937_64 rng(3);
  feed(m, 0, 3.0, 0.0, 0.0, 1.0 * kRadPerDeg, rng);  // slewing 1 deg/s, inclinometer quiet
  EXPECT_TRUE(m.moving(3'000'000));
  EXPECT_NEAR(m.last_rate_rad_per_s(), 1.0 * kRadPerDeg, 1e-6);
}

TEST(InclinometerHistory, NearestSampleAndGap) {
  InclinometerHistory h;
  InclinometerSample s;
  std::uint64_t none = 0;
  EXPECT_FALSE(h.nearest(1000, s, none));
  for (int k = 0; k < 40; ++k) {  // more than the capacity: the oldest go
    InclinometerSample x;
    x.t_mono_us = 200000ull * static_cast<std::uint64_t>(k);
    x.x_rad = k;
    h.push(x);
  }
  EXPECT_EQ(h.size(), InclinometerHistory::kCapacity);
  std::uint64_t gap = 0;
  ASSERT_TRUE(h.nearest(200000ull * 30 + 90000, s, gap));
  EXPECT_EQ(s.x_rad, 30.0);
  EXPECT_EQ(gap, 90000u);
  ASSERT_TRUE(h.nearest(200000ull * 50, s, gap));  // after the last sample: the last, far away
  EXPECT_EQ(s.x_rad, 39.0);
  EXPECT_EQ(gap, 200000ull * 11);
}
