#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "protocol/messages.hpp"

using namespace dss::protocol;

TEST(FixMessage, PayloadIsThe48BytesOfTheDesign) {
  FixMessage m;
  m.t_utc_us = 1622520720250000;  // 2021-06-01T04:12:00.250Z
  m.lat_rad = 0.76197;
  m.lon_rad = -1.38541;
  m.cov_nn_m2 = 30000.1f;
  m.cov_ne_m2 = 120.2f;
  m.cov_ee_m2 = 15000.3f;
  m.sigma_geo_m = 212.4f;
  m.rms_residual_arcsec = 6.1f;
  m.n_stars = 10;
  m.n_frames = 1;
  m.flags = kFixValid | kFixMoving;
  std::uint8_t buf[64];
  ASSERT_EQ(encode_fix(m, buf, sizeof buf), kFixPayloadSize);
  // Offsets of app/protocol/PROTOCOL.md, little-endian.
  std::int64_t t;
  std::memcpy(&t, buf + 0, 8);
  EXPECT_EQ(t, m.t_utc_us);
  double lat, lon;
  std::memcpy(&lat, buf + 8, 8);
  std::memcpy(&lon, buf + 16, 8);
  EXPECT_EQ(lat, m.lat_rad);
  EXPECT_EQ(lon, m.lon_rad);
  float f[5];
  std::memcpy(f, buf + 24, 20);
  EXPECT_EQ(f[0], 30000.1f);
  EXPECT_EQ(f[1], 120.2f);
  EXPECT_EQ(f[2], 15000.3f);
  EXPECT_EQ(f[3], 212.4f);
  EXPECT_EQ(f[4], 6.1f);
  EXPECT_EQ(buf[44], 10);
  EXPECT_EQ(buf[45], 1);
  EXPECT_EQ(buf[46], 0x21);  // bits 0 and 5
  EXPECT_EQ(buf[47], 0x00);

  FixMessage back;
  ASSERT_TRUE(decode_fix(buf, kFixPayloadSize, back));
  EXPECT_EQ(back.t_utc_us, m.t_utc_us);
  EXPECT_EQ(back.lon_rad, m.lon_rad);
  EXPECT_EQ(back.flags, m.flags);
  EXPECT_FALSE(decode_fix(buf, 47, back));
  EXPECT_FALSE(decode_fix(buf, 49, back));
  EXPECT_EQ(encode_fix(m, buf, 47), 0u);
}

TEST(StatusMessage, RoundTripWithCounters) {
  StatusMessage s;
  s.uptime_us = 123456789012ull;
  s.t_utc_us = 1622520720250000;
  s.flags = kStatusTimeSet | kStatusMoving;
  s.last_error_source = static_cast<std::uint8_t>(ErrorSource::kInclinometer);
  s.last_error_code = 4;
  s.fixes_sent = 77;
  s.commands_nak = 2;
  s.tracker.state = SensorState::kOk;
  s.tracker.n_counters = 5;
  for (int i = 0; i < 5; ++i) s.tracker.counters[i] = 1000u + static_cast<std::uint32_t>(i);
  s.inclinometer.state = SensorState::kStale;
  s.inclinometer.n_counters = kMaxSensorCounters;
  s.inclinometer.counters[19] = 0xDEADBEEFu;
  std::uint8_t buf[400];
  const std::size_t n = encode_status(s, buf, sizeof buf);
  EXPECT_EQ(n, 80u + 2 + 5 * 4 + 2 + 20 * 4 + 14);  // the assert fields close it
  StatusMessage back;
  ASSERT_TRUE(decode_status(buf, n, back));
  EXPECT_EQ(back.uptime_us, s.uptime_us);
  EXPECT_EQ(back.fixes_sent, 77u);
  EXPECT_EQ(back.tracker.state, SensorState::kOk);
  EXPECT_EQ(back.tracker.n_counters, 5);
  EXPECT_EQ(back.tracker.counters[4], 1004u);
  EXPECT_EQ(back.inclinometer.counters[19], 0xDEADBEEFu);
  EXPECT_FALSE(decode_status(buf, n - 1, back));
  buf[81] = 200;  // tracker counter count beyond the limit
  EXPECT_FALSE(decode_status(buf, n, back));
}

TEST(StatusMessage, AssertFieldsAfterTheCounters) {
  StatusMessage s;
  s.tracker.n_counters = 2;
  s.inclinometer.n_counters = 3;
  s.assert_count = 2;
  s.assert_file_id = 0x89ABCDEFu;
  s.assert_line = 321;
  s.assert_value = -5;
  std::uint8_t buf[400];
  const std::size_t n = encode_status(s, buf, sizeof buf);
  const std::size_t at = 84 + 4 * 2 + 4 * 3;  // PROTOCOL.md: 84+4k+4m
  ASSERT_EQ(n, at + 14);
  EXPECT_EQ(buf[at], 2);
  EXPECT_EQ(buf[at + 4] | buf[at + 5] << 8 | buf[at + 6] << 16 | static_cast<std::uint32_t>(buf[at + 7]) << 24, 0x89ABCDEFu);
  EXPECT_EQ(buf[at + 8] | buf[at + 9] << 8, 321);
  EXPECT_EQ(buf[at + 10], 0xFB);  // -5, two's complement, little-endian
  EXPECT_EQ(buf[at + 13], 0xFF);
  StatusMessage back;
  ASSERT_TRUE(decode_status(buf, n, back));
  EXPECT_EQ(back.assert_file_id, 0x89ABCDEFu);
  EXPECT_EQ(back.assert_value, -5);
}

TEST(FaultMessage, RoundTripAtTheDocumentedOffsets) {
  const FaultMessage f{3, 0x01020304u, 0x0506, -2, 0x0A0B0C0Du};
  std::uint8_t buf[32];
  ASSERT_EQ(encode_fault(f, buf, sizeof buf), kFaultPayloadSize);
  EXPECT_EQ(buf[0], 3);
  EXPECT_EQ(buf[4], 0x04);
  EXPECT_EQ(buf[8], 0x06);
  EXPECT_EQ(buf[10], 0xFE);
  EXPECT_EQ(buf[14], 0x0D);
  FaultMessage back;
  ASSERT_TRUE(decode_fault(buf, kFaultPayloadSize, back));
  EXPECT_EQ(back.file_id, f.file_id);
  EXPECT_EQ(back.line, f.line);
  EXPECT_EQ(back.value, -2);
  EXPECT_EQ(back.uptime_ms, f.uptime_ms);
  EXPECT_FALSE(decode_fault(buf, kFaultPayloadSize - 1, back));
}

TEST(AckNak, RoundTrip) {
  std::uint8_t buf[16];
  const AckMessage a{kCmdSetEop, 513, 0x01020304u};
  ASSERT_EQ(encode_ack(a, buf, sizeof buf), 7u);
  AckMessage a2;
  ASSERT_TRUE(decode_ack(buf, 7, a2));
  EXPECT_EQ(a2.command_id, kCmdSetEop);
  EXPECT_EQ(a2.command_sequence, 513);
  EXPECT_EQ(a2.settings_crc, 0x01020304u);
  const NakMessage k{kCmdSetCalibration, 9, static_cast<std::uint8_t>(NakReason::kOutOfRange), 6};
  ASSERT_EQ(encode_nak(k, buf, sizeof buf), 5u);
  NakMessage k2;
  ASSERT_TRUE(decode_nak(buf, 5, k2));
  EXPECT_EQ(k2.reason, static_cast<std::uint8_t>(NakReason::kOutOfRange));
  EXPECT_EQ(k2.field, 6);
  EXPECT_FALSE(decode_nak(buf, 4, k2));
}
