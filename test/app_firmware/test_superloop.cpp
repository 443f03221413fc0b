#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "firmware/superloop.hpp"
#include "hal/fake/fake_block_storage.hpp"
#include "hal/fake/fake_serial_port.hpp"
#include "protocol/calibration_cov_link.hpp"
#include "protocol/commands.hpp"
#include "protocol/frame.hpp"

using namespace dss;
using hal::fake::FakeBlockStorage;
using hal::fake::FakeClock;
using hal::fake::FakeSerialPort;

namespace {

using Loop = firmware::Superloop<FakeSerialPort, FakeSerialPort, FakeSerialPort, FakeClock, FakeBlockStorage>;

struct Msg {
  std::uint8_t id;
  std::vector<std::uint8_t> payload;
};

// The board with silent sensors: only the command link and the clock move.
struct Bench {
  FakeSerialPort tracker, incl, link;
  FakeClock clock;
  FakeBlockStorage flash{settings::kStoreBlocks, settings::kStoreRawBlockBytes};
  Loop loop{tracker, incl, link, clock, flash};
  protocol::FrameReceiver rx;
  std::uint16_t seq = 0;

  void send(std::uint8_t id, const std::uint8_t* p, std::size_t n, int corrupt_byte = -1) {
    std::uint8_t wire[protocol::kMaxWireSize];
    const std::size_t k = protocol::encode_frame(id, seq++, p, n, wire, sizeof wire);
    if (corrupt_byte >= 0) wire[corrupt_byte] ^= 0x04;
    link.push_rx(std::span<const std::uint8_t>(wire, k));
  }
  std::vector<Msg> run(int steps, std::uint64_t dt_us = 1000) {
    for (int i = 0; i < steps; ++i) {
      loop.step();
      clock.advance_us(dt_us);
    }
    std::vector<Msg> out;
    for (std::uint8_t b : link.take_tx())
      if (rx.push(b) == protocol::RxEvent::kFrame)
        out.push_back({rx.frame().message_id,
                       std::vector<std::uint8_t>(rx.frame().payload, rx.frame().payload + rx.frame().payload_size)});
    return out;
  }
};

std::vector<std::uint8_t> settings_bytes(const protocol::Settings& s) {
  std::vector<std::uint8_t> b(protocol::kMaxPayload);
  b.resize(protocol::write_settings(s, b.data(), b.size()));
  return b;
}

// PROTOCOL.md's settings_crc: CRC-32C of the SETTINGS payload and the covariance group after it.
std::uint32_t crc_of(const protocol::Settings& s) {
  std::vector<std::uint8_t> b = settings_bytes(s);
  const std::size_t n = b.size();
  b.resize(n + 512);
  b.resize(n + protocol::write_calibration_cov(s.calibration_cov, b.data() + n, 512));
  return protocol::crc32c(b.data(), b.size());
}

const Msg* find(const std::vector<Msg>& v, std::uint8_t id) {
  for (const Msg& m : v)
    if (m.id == id) return &m;
  return nullptr;
}

}  // namespace

TEST(Superloop, StatusOncePerSecondWithSilentSensors) {
  Bench b;
  b.loop.start();
  const auto msgs = b.run(3500, 1000);  // 3.5 s of 1 ms iterations
  int status = 0;
  for (const Msg& m : msgs) {
    ASSERT_EQ(m.id, protocol::kMsgStatus);
    ++status;
    protocol::StatusMessage s;
    ASSERT_TRUE(protocol::decode_status(m.payload.data(), m.payload.size(), s));
    EXPECT_EQ(s.tracker.n_counters, 20);
    EXPECT_EQ(s.inclinometer.n_counters, 20);
    EXPECT_TRUE(s.flags & protocol::kStatusDefaultCalibration);
    EXPECT_FALSE(s.flags & protocol::kStatusTimeSet);
  }
  EXPECT_EQ(status, 4);  // at 0, 1, 2, 3 s
  EXPECT_EQ(b.loop.counters().fixes_sent, 0u);
  // The tracker driver asked (and is retrying); nothing blocked.
  EXPECT_GT(b.tracker.tx().size(), 0u);
}

TEST(Superloop, AcceptedCommandIsStoredAckedAndSurvivesAReboot) {
  Bench b;
  b.loop.start();
  protocol::CalibrationSettings cal;
  cal.dt_s = 0.25;
  cal.scale[0] = 1.002;
  std::uint8_t p[protocol::kMaxPayload];
  b.send(protocol::kCmdSetCalibration, p, protocol::encode_group(cal, p, sizeof p));
  const auto msgs = b.run(10);
  const Msg* ack = find(msgs, protocol::kMsgAck);
  ASSERT_NE(ack, nullptr);
  protocol::AckMessage a;
  ASSERT_TRUE(protocol::decode_ack(ack->payload.data(), ack->payload.size(), a));
  EXPECT_EQ(a.command_id, protocol::kCmdSetCalibration);
  EXPECT_EQ(b.loop.settings().calibration.dt_s, 0.25);
  EXPECT_EQ(b.loop.settings().calibration_set, 1);
  EXPECT_EQ(a.settings_crc, crc_of(b.loop.settings()));

  Loop rebooted{b.tracker, b.incl, b.link, b.clock, b.flash};
  rebooted.start();
  EXPECT_EQ(rebooted.settings().calibration.dt_s, 0.25);
  EXPECT_EQ(rebooted.settings().calibration.scale[0], 1.002);
}

TEST(Superloop, CorruptedOrOutOfRangeCommandIsNakedAndChangesNothing) {
  Bench b;
  b.loop.start();
  const auto before = settings_bytes(b.loop.settings());
  const int writes_before = b.flash.writes;
  protocol::CalibrationSettings cal;
  cal.dt_s = 5.0;
  std::uint8_t p[protocol::kMaxPayload];
  const std::size_t n = protocol::encode_group(cal, p, sizeof p);
  b.send(protocol::kCmdSetCalibration, p, n, 30);  // one bit flipped on the wire
  cal.dt_s = 600.0;                                // out of range (+-60 s)
  b.send(protocol::kCmdSetCalibration, p, protocol::encode_group(cal, p, sizeof p));
  b.send(0x1B, p, 0);                              // not a command we know
  const auto msgs = b.run(20);
  std::vector<protocol::NakMessage> naks;
  for (const Msg& m : msgs) {
    EXPECT_NE(m.id, protocol::kMsgAck);
    if (m.id != protocol::kMsgNak) continue;
    protocol::NakMessage k;
    ASSERT_TRUE(protocol::decode_nak(m.payload.data(), m.payload.size(), k));
    naks.push_back(k);
  }
  ASSERT_EQ(naks.size(), 3u);
  EXPECT_EQ(naks[0].reason, static_cast<std::uint8_t>(protocol::NakReason::kBadCrc));
  EXPECT_EQ(naks[1].reason, static_cast<std::uint8_t>(protocol::NakReason::kOutOfRange));
  EXPECT_EQ(naks[1].field, 6);  // dt_s
  EXPECT_EQ(naks[2].reason, static_cast<std::uint8_t>(protocol::NakReason::kUnknownCommand));
  EXPECT_EQ(settings_bytes(b.loop.settings()), before);
  EXPECT_EQ(b.flash.writes, writes_before);
  EXPECT_EQ(b.loop.counters().commands_nak, 3u);
}

TEST(Superloop, FailedStoreIsNakedAndTheOldSettingsStay) {
  Bench b;
  b.loop.start();
  b.flash.set_failing(true);
  protocol::EopSettings eop;
  eop.dut1_s = 0.1;
  std::uint8_t p[protocol::kMaxPayload];
  b.send(protocol::kCmdSetEop, p, protocol::encode_group(eop, p, sizeof p));
  const auto msgs = b.run(10);
  const Msg* nak = find(msgs, protocol::kMsgNak);
  ASSERT_NE(nak, nullptr);
  protocol::NakMessage k;
  ASSERT_TRUE(protocol::decode_nak(nak->payload.data(), nak->payload.size(), k));
  EXPECT_EQ(k.reason, static_cast<std::uint8_t>(protocol::NakReason::kStorageFailed));
  EXPECT_EQ(b.loop.settings().eop.dut1_s, 0.0);
}

TEST(Superloop, GetSettingsAndSetTime) {
  Bench b;
  b.loop.start();
  std::uint8_t p[16];
  protocol::encode_set_time(1622520720000000LL, p, sizeof p);
  b.send(protocol::kCmdSetTime, p, 8);
  b.send(protocol::kCmdGetSettings, p, 0);
  const auto msgs = b.run(1200);
  const Msg* s = find(msgs, protocol::kMsgSettings);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->payload, settings_bytes(protocol::Settings{}));
  // The STATUS after SET_TIME carries the time.
  bool timed = false;
  for (const Msg& m : msgs) {
    if (m.id != protocol::kMsgStatus) continue;
    protocol::StatusMessage st;
    ASSERT_TRUE(protocol::decode_status(m.payload.data(), m.payload.size(), st));
    if (st.flags & protocol::kStatusTimeSet) {
      timed = true;
      EXPECT_EQ(st.t_utc_us, 1622520720000000LL + static_cast<std::int64_t>(st.uptime_us));
    }
  }
  EXPECT_TRUE(timed);
}

TEST(Superloop, CovarianceUploadInTwoPartsIsReadBackAndSurvivesAReboot) {
  Bench b;
  b.loop.start();
  protocol::CalibrationCovSettings cov;
  cov.present = 1;
  cov.factor[protocol::cov_factor_index(7, 7)] = 1e-5f;  // dphi, rad
  cov.factor[protocol::cov_factor_index(2, 0)] = -3e-6f;
  std::uint8_t p[protocol::kMaxPayload];
  b.send(protocol::kCmdSetCalibrationCov, p, protocol::encode_set_calibration_cov(cov, 0, p, sizeof p));
  auto msgs = b.run(10);
  const std::uint32_t crc_before = crc_of(protocol::Settings{});
  protocol::AckMessage a;
  ASSERT_NE(find(msgs, protocol::kMsgAck), nullptr);
  ASSERT_TRUE(protocol::decode_ack(find(msgs, protocol::kMsgAck)->payload.data(), 7, a));
  EXPECT_EQ(a.settings_crc, crc_before);  // staged only
  EXPECT_EQ(b.loop.settings().calibration_cov.present, 0);
  b.send(protocol::kCmdSetCalibrationCov, p, protocol::encode_set_calibration_cov(cov, 1, p, sizeof p));
  b.send(protocol::kCmdGetSettings, p, 0);
  msgs = b.run(40);
  ASSERT_EQ(b.loop.settings().calibration_cov.present, 1);
  ASSERT_TRUE(protocol::decode_ack(find(msgs, protocol::kMsgAck)->payload.data(), 7, a));
  EXPECT_EQ(a.command_id, protocol::kCmdSetCalibrationCov);
  EXPECT_EQ(a.settings_crc, crc_of(b.loop.settings()));
  EXPECT_NE(a.settings_crc, crc_before);
  // GET_SETTINGS: SETTINGS, part 0, part 1, then its ACK.
  std::vector<std::uint8_t> ids;
  for (const Msg& m : msgs)
    if (m.id != protocol::kMsgStatus) ids.push_back(m.id);
  const std::vector<std::uint8_t> want = {protocol::kMsgAck, protocol::kMsgSettings, protocol::kMsgCalibrationCov,
                                          protocol::kMsgCalibrationCov, protocol::kMsgAck};
  EXPECT_EQ(ids, want);
  protocol::CovReadback rb;
  for (const Msg& m : msgs) {
    if (m.id == protocol::kMsgCalibrationCov) {
      EXPECT_TRUE(rb.add(m.payload.data(), m.payload.size()));
    }
  }
  protocol::CalibrationCovSettings got;
  ASSERT_TRUE(rb.result(got));
  EXPECT_EQ(got.present, 1);
  EXPECT_EQ(std::memcmp(got.factor, cov.factor, sizeof cov.factor), 0);

  Loop rebooted{b.tracker, b.incl, b.link, b.clock, b.flash};
  rebooted.start();
  EXPECT_EQ(rebooted.settings().calibration_cov.factor[protocol::cov_factor_index(7, 7)], 1e-5f);
  EXPECT_EQ(rebooted.settings().calibration_cov.factor[protocol::cov_factor_index(2, 0)], -3e-6f);
}

// A frame refused on the wire (bad CRC) ends an upload in progress like a refused command: the
// part 1 after it does not pair itself with the part 0 before it.
TEST(Superloop, CorruptedFrameBetweenTheCovarianceParts) {
  Bench b;
  b.loop.start();
  protocol::CalibrationCovSettings cov;
  cov.present = 1;
  cov.factor[0] = 1e-5f;
  std::uint8_t p[protocol::kMaxPayload];
  b.send(protocol::kCmdSetCalibrationCov, p, protocol::encode_set_calibration_cov(cov, 0, p, sizeof p));
  b.send(protocol::kCmdSetCalibrationCov, p, protocol::encode_set_calibration_cov(cov, 0, p, sizeof p), 30);
  b.send(protocol::kCmdSetCalibrationCov, p, protocol::encode_set_calibration_cov(cov, 1, p, sizeof p));
  const auto msgs = b.run(40);
  std::vector<std::uint8_t> reasons;
  for (const Msg& m : msgs) {
    protocol::NakMessage k;
    if (m.id == protocol::kMsgNak && protocol::decode_nak(m.payload.data(), m.payload.size(), k)) reasons.push_back(k.reason);
  }
  const std::vector<std::uint8_t> want = {static_cast<std::uint8_t>(protocol::NakReason::kBadCrc),
                                          static_cast<std::uint8_t>(protocol::NakReason::kInconsistent)};
  EXPECT_EQ(reasons, want);
  EXPECT_EQ(b.loop.settings().calibration_cov.present, 0);
}
