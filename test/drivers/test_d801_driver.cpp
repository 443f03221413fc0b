// Tuff Tilt ("D801") polled driver against the emulated unit on a fake port and clock.
#include <gtest/gtest.h>

#include <string>

#include "emulators/tilt_device.hpp"
#include "fake_link.hpp"
#include "tufftilt/d801_driver.hpp"

namespace dss::tufftilt {
namespace {

using emu::SceneConfig;
using emu::SceneModel;
using emu::TiltDevice;
using hal::fake::FakeSerialPort;

std::string text(const std::vector<std::uint8_t>& b) { return std::string(b.begin(), b.end()); }

template <typename D>
void check_accounting(const D& drv) {
  const auto c = drv.counters();
  EXPECT_EQ(c.requests, c.readings + c.lost + (drv.busy() ? 1u : 0u));
}

TEST(D801Driver, StartUpSequenceThenPolledReads) {
  FakeSerialPort port;
  D801Config cfg;
  cfg.startup_gap_us = 10'000;
  D801Driver<FakeSerialPort> drv(port, cfg);
  drv.poll(0);
  EXPECT_EQ(text(port.take_tx()), "*9900ECHO-OFF\r\n*9900XYC-OFF\r\n*9900SO-XDR\r\n");
  EXPECT_EQ(port.count(hal::fake::SerialOp::kDiscardInput), 1u);
  EXPECT_FALSE(drv.started());
  drv.poll(5'000);
  EXPECT_TRUE(port.tx().empty());
  drv.poll(10'000);
  EXPECT_TRUE(drv.started());
  EXPECT_EQ(text(port.take_tx()), "*9900XY\r\n");
  port.push_rx("$YXXDR,A,-00.920,D,N,A,-00.210,D,E,C,030.045,C,T-N1212*57\r\n");
  EXPECT_EQ(drv.poll(20'000), D801DriverEvent::kReading);
  EXPECT_DOUBLE_EQ(drv.reading().x_deg, -0.210);
  EXPECT_DOUBLE_EQ(drv.reading().y_deg, -0.920);
  EXPECT_DOUBLE_EQ(drv.reading().temp_c, 30.045);
}

TEST(D801Driver, SimFormatAndNoEchoOffWhenConfigured) {
  FakeSerialPort port;
  D801Config cfg;
  cfg.format = D801Format::kSim;
  cfg.echo_off = false;
  D801Driver<FakeSerialPort> drv(port, cfg);
  drv.poll(0);
  EXPECT_EQ(text(port.take_tx()), "*9900XYC-OFF\r\n*9900SO-SIM\r\n");
}

TEST(D801Driver, ReadingsFromTheEmulatorArriveIntactDespiteItsEcho) {
  SceneModel scene(SceneConfig{});
  TiltDevice dev(scene);  // starts echoing, SIM
  dev.latency_us = 3000;
  test::FakeLink link(dev);
  D801Config cfg;
  cfg.period_us = 20'000;
  cfg.startup_gap_us = 5000;
  D801Driver<FakeSerialPort> drv(link.port, cfg);
  std::size_t got = 0;
  link.run(drv, 1'000'000, 1000, [&](D801DriverEvent e) {
    ASSERT_NE(e, D801DriverEvent::kLost);
    if (e != D801DriverEvent::kReading) return;
    ASSERT_LT(got, dev.sent_log.size());
    EXPECT_DOUBLE_EQ(drv.reading().x_deg, dev.sent_log[got].x_deg);
    EXPECT_DOUBLE_EQ(drv.reading().y_deg, dev.sent_log[got].y_deg);
    EXPECT_DOUBLE_EQ(drv.reading().temp_c, dev.sent_log[got].temp_c);
    EXPECT_EQ(drv.reading().format, D801Format::kXdr);
    ++got;
  });
  EXPECT_GE(got, 45u);
  EXPECT_FALSE(dev.echo);
  EXPECT_EQ(dev.format, D801Format::kXdr);
  EXPECT_EQ(drv.counters().lost, 0u);
  check_accounting(drv);
}

TEST(D801Driver, ErrReplyIsRejectedAndRetried) {
  FakeSerialPort port;
  D801Config cfg;
  cfg.startup_gap_us = 0;
  D801Driver<FakeSerialPort> drv(port, cfg);
  drv.poll(0);
  drv.poll(1);
  port.take_tx();
  port.push_rx("ERR XY BUSY\r\n");
  EXPECT_EQ(drv.poll(1000), D801DriverEvent::kNone);
  EXPECT_EQ(drv.counters().rejected_replies, 1u);
  EXPECT_EQ(drv.counters().retries, 1u);
  EXPECT_EQ(drv.counters().line.error_replies, 1u);
  EXPECT_STREQ(drv.last_error_reply(), "ERR XY BUSY");
  EXPECT_EQ(text(port.take_tx()), "*9900XY\r\n");
  port.push_rx("$YXXDR,A,-00.920,D,N,A,-00.210,D,E,C,030.045,C,T-N1212*57\r\n");
  EXPECT_EQ(drv.poll(2000), D801DriverEvent::kReading);
}

TEST(D801Driver, DamagedLinesAreCountedAndTheWaitGoesOnForTheIntactReply) {
  FakeSerialPort port;
  D801Config cfg;
  cfg.startup_gap_us = 0;
  cfg.max_retries = 1;
  D801Driver<FakeSerialPort> drv(port, cfg);
  drv.poll(0);
  drv.poll(1);
  port.take_tx();
  port.push_rx("$YXXDR,A,-00.920,D,N,A,-00.210,D,E,C,030.045,C,T-N1212*56\r\n");  // checksum
  EXPECT_EQ(drv.poll(1000), D801DriverEvent::kNone);
  port.push_rx("$055.000,000.000,020.000,N1\r\n");  // out of range
  EXPECT_EQ(drv.poll(2000), D801DriverEvent::kNone);
  port.push_rx("$YXXDR,A,-00.920,D,N,A,-0\r\n\xff\x80\x01\r\n*9900XY\r\n");  // truncated, garbage, echo
  EXPECT_EQ(drv.poll(3000), D801DriverEvent::kNone);
  EXPECT_TRUE(port.take_tx().empty()) << "no retry: the attempt is still waiting";
  port.push_rx("$YXXDR,A,-00.920,D,N,A,-00.210,D,E,C,030.045,C,T-N1212*57\r\n");
  EXPECT_EQ(drv.poll(4000), D801DriverEvent::kReading);
  EXPECT_DOUBLE_EQ(drv.reading().x_deg, -0.210);
  const auto c = drv.counters();
  EXPECT_EQ(c.line.checksum_errors, 1u);
  EXPECT_EQ(c.line.out_of_range, 1u);
  EXPECT_EQ(c.line.format_errors, 1u);
  EXPECT_EQ(c.line.garbage_lines, 1u);
  EXPECT_EQ(c.line.echoes, 1u);
  EXPECT_EQ(c.rejected_replies, 3u);
  EXPECT_EQ(c.retries, 0u);
  EXPECT_EQ(c.unsolicited, 0u);
  EXPECT_EQ(c.readings, 1u);
  check_accounting(drv);
}

TEST(D801Driver, OnlyDamagedLinesUntilTheDeadlineLoseTheReadingNeverDeliverIt) {
  FakeSerialPort port;
  D801Config cfg;
  cfg.startup_gap_us = 0;
  cfg.max_retries = 1;
  cfg.timeout_us = 10'000;
  cfg.period_us = 1'000'000;
  D801Driver<FakeSerialPort> drv(port, cfg);
  int lost = 0, readings = 0;
  for (std::uint64_t t = 0; t < 30'000; t += 1000) {
    port.push_rx("$YXXDR,A,-00.920,D,N,A,-00.210,D,E,C,030.045,C,T-N1212*56\r\n");
    const D801DriverEvent e = drv.poll(t);
    lost += e == D801DriverEvent::kLost;
    readings += e == D801DriverEvent::kReading;
  }
  EXPECT_EQ(lost, 1);
  EXPECT_EQ(readings, 0);
  EXPECT_EQ(drv.counters().timeouts, 2u);
  EXPECT_EQ(drv.counters().retries, 1u);
  check_accounting(drv);
}

// A noisy line and a unit reset mid-reply: before every reply a garbage line and a truncated
// copy of the reading. Every reading still arrives, each equal to the one the unit sent.
TEST(D801Driver, AGarbageLineAndATruncatedReadingBeforeEveryReplyLoseNothing) {
  SceneModel scene(SceneConfig{});
  TiltDevice dev(scene);
  dev.latency_us = 3000;
  emu::FaultConfig f;
  f.noise_prefix = 1.0;
  f.seed = 11;
  test::FakeLink link(dev, f);
  D801Config cfg;
  cfg.period_us = 20'000;
  cfg.startup_gap_us = 5000;
  D801Driver<FakeSerialPort> drv(link.port, cfg);
  std::size_t got = 0;
  link.run(drv, 2'000'000, 1000, [&](D801DriverEvent e) {
    ASSERT_NE(e, D801DriverEvent::kLost);
    if (e != D801DriverEvent::kReading) return;
    ASSERT_LT(got, dev.sent_log.size());
    EXPECT_DOUBLE_EQ(drv.reading().x_deg, dev.sent_log[got].x_deg);
    EXPECT_DOUBLE_EQ(drv.reading().y_deg, dev.sent_log[got].y_deg);
    EXPECT_DOUBLE_EQ(drv.reading().temp_c, dev.sent_log[got].temp_c);
    ++got;
  });
  const auto c = drv.counters();
  EXPECT_GE(got, 90u);
  EXPECT_EQ(got, c.readings);
  EXPECT_GE(link.faults.counters().noise_prefixes, got);
  EXPECT_EQ(c.lost, 0u);
  EXPECT_EQ(c.retries, 0u);
  EXPECT_EQ(c.unsolicited, 0u);
  EXPECT_GT(c.rejected_replies + c.line.garbage_lines, got);
  check_accounting(drv);
}

TEST(D801Driver, SilentUnitTimesOutAndUnsolicitedLinesAreStale) {
  FakeSerialPort port;
  D801Config cfg;
  cfg.startup_gap_us = 0;
  cfg.timeout_us = 10'000;
  cfg.period_us = 1'000'000;
  D801Driver<FakeSerialPort> drv(port, cfg);
  int lost = 0;
  for (std::uint64_t t = 0; t < 100'000; t += 1000) lost += drv.poll(t) == D801DriverEvent::kLost;
  EXPECT_EQ(lost, 1);
  EXPECT_EQ(drv.counters().timeouts, 3u);
  port.push_rx("$001.000,002.000,020.000,N1\r\n");  // a late reply: nobody asked
  drv.poll(200'000);
  EXPECT_EQ(drv.counters().unsolicited, 1u);
  EXPECT_EQ(drv.counters().readings, 0u);
  check_accounting(drv);
}

TEST(D801Driver, ReconnectionRerunsTheStartUpSequence) {
  SceneModel scene(SceneConfig{});
  TiltDevice dev(scene);
  test::FakeLink link(dev);
  D801Config cfg;
  cfg.period_us = 20'000;
  cfg.timeout_us = 30'000;
  cfg.startup_gap_us = 5'000;
  D801Driver<FakeSerialPort> drv(link.port, cfg);
  int readings = 0;
  auto count = [&](D801DriverEvent e) { readings += e == D801DriverEvent::kReading; };
  link.run(drv, 300'000, 1000, count);
  link.port.set_disconnected(true);
  link.run(drv, 200'000, 1000, count);
  EXPECT_TRUE(drv.disconnected());
  dev.echo = true;  // the unit was power-cycled while away
  dev.format = D801Format::kSim;
  link.port.set_disconnected(false);
  const int before = readings;
  link.run(drv, 300'000, 1000, count);
  EXPECT_EQ(drv.counters().startups, 2u);
  EXPECT_EQ(drv.counters().disconnects, 1u);
  EXPECT_EQ(dev.format, D801Format::kXdr);
  EXPECT_GT(readings, before + 5);
  check_accounting(drv);
}

TEST(D801Driver, AReconnectionDuringTheStartUpStartsItAgain) {
  SceneModel scene(SceneConfig{});
  TiltDevice dev(scene);
  test::FakeLink link(dev);
  D801Config cfg;
  cfg.period_us = 20'000;
  cfg.startup_gap_us = 50'000;
  D801Driver<FakeSerialPort> drv(link.port, cfg);
  int readings = 0;
  auto count = [&](D801DriverEvent e) { readings += e == D801DriverEvent::kReading; };
  link.run(drv, 3'000, 1000, count);  // the start-up commands are out, the settling gap runs
  ASSERT_FALSE(drv.started());
  link.port.set_disconnected(true);
  link.run(drv, 5'000, 1000, count);
  dev.echo = true;  // power-cycled while away: echo on, SIM format again
  dev.format = D801Format::kSim;
  link.port.set_disconnected(false);
  link.port.push_rx("N1212 READY\r\n");  // whatever it prints on power-up
  link.run(drv, 300'000, 1000, count);
  EXPECT_EQ(drv.counters().startups, 2u);
  EXPECT_EQ(dev.format, D801Format::kXdr);
  EXPECT_FALSE(dev.echo);
  EXPECT_GT(readings, 5);
  check_accounting(drv);
}

}  // namespace
}  // namespace dss::tufftilt
