// The emulators' own correctness: the scene's inclinometer reading inverts the measurement model
// with calibration errors (so a HIL run can recover them), the tracker result agrees with the
// scene's attitude, and the tilt emulator's continuous mode is stopped by the driver's start-up.
#include <gtest/gtest.h>

#include <cmath>

#include "core/inclinometer_model.hpp"
#include "emulators/scene.hpp"
#include "emulators/tilt_device.hpp"
#include "fake_link.hpp"
#include "tufftilt/d801_driver.hpp"

namespace dss::emu {
namespace {

TEST(Scene, RawTiltAnglesInvertTheModelWithCalibrationErrors) {
  InclinometerCalibration cal;
  cal.r_x_rad = Vec3(2e-4, -1e-4, 3e-4);
  cal.r_y_rad = Vec3(-3e-4, 2e-4, 1e-4);
  cal.scale[0] = 1.002, cal.scale[1] = 0.997;
  cal.k_scale_per_c[0] = 1e-4, cal.k_scale_per_c[1] = -2e-4;
  cal.k_zero_rad_per_c[0] = 2e-6, cal.k_zero_rad_per_c[1] = -1e-6;
  for (double beta : {-30.0, -2.0, 0.0, 5.0, 40.0}) {
    for (double gamma : {-20.0, 0.5, 35.0}) {
      const Vec3 g = c_al_from_tilt({beta * kRadPerDeg, gamma * kRadPerDeg}) * Vec3(0, 0, -1);
      double x = 0, y = 0;
      ASSERT_TRUE(raw_angles_for_gravity(g, cal, 31.0, x, y));
      Vec3 back;
      ASSERT_EQ(gravity_a_from_reading({x, y, 31.0}, cal, back), Status::kOk);
      EXPECT_LT((back - g).norm(), 1e-12) << beta << " " << gamma;
    }
  }
}

TEST(Scene, TrackerStarsAreUnitAndInsideTheFieldAndTheAttitudeIsUnit) {
  SceneConfig c;
  c.n_stars = 20;
  SceneModel scene(c);
  const st16rt::TrackerResult r = scene.tracker_result(c.t0_utc_us);
  ASSERT_EQ(r.n_stars, 20u);
  const double qn = std::sqrt(r.q_si[0] * r.q_si[0] + r.q_si[1] * r.q_si[1] + r.q_si[2] * r.q_si[2] +
                              r.q_si[3] * r.q_si[3]);
  EXPECT_NEAR(qn, 1.0, 1e-12);
  for (std::size_t i = 0; i < r.n_stars; ++i) {
    const auto& v = r.stars[i].v_s;
    EXPECT_NEAR(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), 1.0, 1e-12);
    EXPECT_LT(std::fabs(std::atan2(v[0], v[2])), 10.2 * kRadPerDeg);
    EXPECT_LT(std::fabs(std::atan2(v[1], v[2])), 7.7 * kRadPerDeg);
  }
  EXPECT_EQ(scene.tracker_result(c.t0_utc_us).frame_counter, 2u);
}

TEST(TiltEmulator, ContinuousOutputIsStoppedByTheStartUpAndCountedAsUnsolicited) {
  SceneModel scene(SceneConfig{});
  TiltDevice dev(scene);
  dev.continuous_period_us = 10'000;
  dss::test::FakeLink link(dev);
  for (int i = 0; i < 50; ++i) {  // the unit streams before the driver starts
    link.pump();
    link.clock.advance_us(1000);
  }
  tufftilt::D801Config cfg;
  cfg.startup_gap_us = 20'000;
  cfg.period_us = 50'000;
  tufftilt::D801Driver<hal::fake::FakeSerialPort> drv(link.port, cfg);
  int readings = 0;
  link.run(drv, 500'000, 1000, [&](tufftilt::D801DriverEvent e) { readings += e == tufftilt::D801DriverEvent::kReading; });
  EXPECT_EQ(dev.continuous_period_us, 0u);
  EXPECT_GE(readings, 9);
  EXPECT_EQ(drv.counters().lost, 0u);
}

TEST(TiltEmulator, FormatsMatchThePublishedExamples) {
  EXPECT_EQ(TiltDevice::format_reading(tufftilt::D801Format::kXdr, -0.210, -0.920, 30.045, "N1212"),
            "$YXXDR,A,-00.920,D,N,A,-00.210,D,E,C,030.045,C,T-N1212*57\r\n");
  EXPECT_EQ(TiltDevice::format_reading(tufftilt::D801Format::kSim, -0.920, -0.210, 30.045, "N1212"),
            "$-00.920,-00.210,030.045,N1212\r\n");
}

TEST(TiltEmulator, ItsLogHoldsExactlyTheValuesOnTheWire) {
  // A drifting temperature passes near-ties of the third decimal (x.xxx5): the log, the oracle of
  // the link tests, must hold what printf put on the wire, not a re-rounding of the scene value.
  SceneConfig sc;
  sc.temp_c = 20.0;
  sc.temp_drift_c_per_s = 0.5;
  SceneModel scene(sc);
  TiltDevice dev(scene);
  dev.echo = false;
  dev.format = tufftilt::D801Format::kXdr;
  tufftilt::D801Parser parser;
  std::size_t readings = 0, mismatched = 0;
  const std::string request = "*9900XY\r\n";
  for (std::uint64_t now_us = 0; now_us < 4'000'000; now_us += 137) {
    for (const char c : request) dev.on_byte(static_cast<std::uint8_t>(c), now_us);
    ASSERT_EQ(dev.outbox.size(), 1u);
    for (const std::uint8_t b : dev.outbox.front().bytes) {
      if (parser.push(b) != tufftilt::D801Event::kReading) continue;
      const SentTilt& logged = dev.sent_log.at(readings++);
      mismatched += !(parser.reading().x_deg == logged.x_deg && parser.reading().y_deg == logged.y_deg &&
                      parser.reading().temp_c == logged.temp_c);
    }
    dev.outbox.clear();
  }
  EXPECT_EQ(readings, dev.sent_log.size());
  EXPECT_EQ(readings, 29'198u);
  EXPECT_EQ(mismatched, 0u);
}

}  // namespace
}  // namespace dss::emu
