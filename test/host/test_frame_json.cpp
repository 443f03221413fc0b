#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "host/frame_json.hpp"
#include "protocol/frame.hpp"
#include "protocol/messages.hpp"
#include "protocol/nmea.hpp"

using namespace dss;
using namespace dss::protocol;
using Bytes = std::vector<std::uint8_t>;

namespace {

void append_frame(Bytes& stream, std::uint8_t id, std::uint16_t seq, const std::uint8_t* p,
                  std::size_t n) {
  std::uint8_t w[kMaxWireSize];
  const std::size_t k = encode_frame(id, seq, p, n, w, sizeof w);
  ASSERT_GT(k, 0u);
  stream.insert(stream.end(), w, w + k);
}

FixMessage sample_fix() {
  FixMessage m;
  m.t_utc_us = 1622520720250000;
  m.lat_rad = 43.6577 / 57.295779513082320876798;
  m.lon_rad = -79.3788 / 57.295779513082320876798;
  m.cov_nn_m2 = 30000.0f;
  m.cov_ne_m2 = 120.0f;
  m.cov_ee_m2 = 15000.0f;
  m.sigma_geo_m = 212.5f;
  m.rms_residual_arcsec = 6.0f;
  m.n_stars = 10;
  m.n_frames = 1;
  m.flags = kFixValid | kFixOutliersRejected;
  return m;
}

}  // namespace

TEST(FormatUtc, MatchesTheCalendar) {
  // References from Python's datetime.fromtimestamp(t, timezone.utc).
  EXPECT_EQ(host::format_utc_us(1622520720250000), "2021-06-01T04:12:00.250Z");
  EXPECT_EQ(host::format_utc_us(0), "1970-01-01T00:00:00.000Z");
  EXPECT_EQ(host::format_utc_us(951782400000000), "2000-02-29T00:00:00.000Z");
  EXPECT_EQ(host::format_utc_us(4102444799999999), "2099-12-31T23:59:59.999999Z");
  EXPECT_EQ(host::format_utc_us(-1000000), "1969-12-31T23:59:59.000Z");
}

TEST(FrameStreamDecoder, FixStatusUnknownAndBadFrames) {
  Bytes stream;
  std::uint8_t p[kMaxPayload];
  std::size_t n = encode_fix(sample_fix(), p, sizeof p);
  append_frame(stream, kMsgFix, 1, p, n);
  const std::size_t corrupt_at = stream.size() + 5;
  append_frame(stream, kMsgFix, 2, p, n);
  stream[corrupt_at] ^= 0x10;                   // CRC failure
  append_frame(stream, 0x7E, 3, p, 4);          // unknown id: skipped
  append_frame(stream, kMsgFix, 4, p, n - 1);   // wrong size: bad payload
  StatusMessage s;
  s.flags = kStatusTimeSet;
  s.t_utc_us = 1622520720000000;
  s.tracker.state = SensorState::kStale;
  s.tracker.n_counters = 2;
  s.tracker.counters[1] = 9;
  n = encode_status(s, p, sizeof p);
  append_frame(stream, kMsgStatus, 5, p, n);
  FixMessage bad = sample_fix();
  bad.flags = kFixIllConditioned;
  n = encode_fix(bad, p, sizeof p);
  append_frame(stream, kMsgFix, 6, p, n);

  std::vector<nlohmann::ordered_json> lines;
  std::vector<std::string> errors;
  host::FrameStreamDecoder d([&](const nlohmann::ordered_json& j) { lines.push_back(j); },
                             [&](std::uint64_t, const std::string& e) { errors.push_back(e); });
  d.push(stream.data(), stream.size());
  d.finish();  // the last FIX waits for an INTEGRITY message that never comes
  ASSERT_EQ(lines.size(), 3u);
  const auto& f = lines[0];
  EXPECT_EQ(f["type"], "fix");
  EXPECT_EQ(f["t"], "2021-06-01T04:12:00.250Z");
  EXPECT_NEAR(f["lat_deg"].get<double>(), 43.6577, 1e-12);
  EXPECT_NEAR(f["lon_deg"].get<double>(), -79.3788, 1e-12);
  EXPECT_EQ(f["sigma_geo_m"], 212.5);
  EXPECT_EQ(f["cov_north_east_m2"][0][1], 120.0);
  EXPECT_EQ(f["cov_north_east_m2"][1][0], 120.0);
  EXPECT_EQ(f["n_stars"], 10);
  EXPECT_EQ(f["n_frames"], 1);
  EXPECT_EQ(f["rms_residual_arcsec"], 6.0);
  EXPECT_EQ(f["valid"], true);
  EXPECT_EQ(f["outliers_rejected"], true);
  EXPECT_EQ(lines[1]["type"], "status");
  EXPECT_EQ(lines[1]["t"], "2021-06-01T04:12:00.000Z");
  EXPECT_EQ(lines[1]["tracker"]["state"], "stale");
  EXPECT_EQ(lines[1]["tracker"]["counters"]["results"], 9);
  EXPECT_EQ(lines[2]["valid"], false);
  EXPECT_EQ(lines[2]["error"], "ill-conditioned star geometry");
  EXPECT_EQ(d.counts().unknown_ids, 1u);
  EXPECT_EQ(d.bad_frames(), 2u);
  EXPECT_EQ(errors.size(), 2u);
}

TEST(FrameStreamDecoder, ImplausibleValidFixesAreShownInvalidAndCounted) {
  // A frame with a good CRC whose FIX says valid but cannot be: shown invalid with the reason,
  // counted, never passed on as a position.
  std::vector<FixMessage> fixes(10, sample_fix());
  fixes[0].lat_rad = std::numeric_limits<double>::quiet_NaN();
  fixes[1].lat_rad = 4.0;
  fixes[2].lon_rad = -7.0;
  fixes[3].sigma_geo_m = -1.0f;
  fixes[4].cov_ee_m2 = std::numeric_limits<float>::infinity();
  fixes[5].n_stars = 2;
  fixes[6].cov_ne_m2 = 30000.0f;  // |cov_ne| > sqrt(nn ee): not positive semi-definite
  fixes[7].rms_residual_arcsec = std::numeric_limits<float>::quiet_NaN();
  fixes[8].n_frames = 0;
  fixes[9].t_utc_us = std::numeric_limits<std::int64_t>::max();
  Bytes stream;
  std::uint8_t p[kMaxPayload];
  for (std::size_t k = 0; k < fixes.size(); ++k) {
    const std::size_t n = encode_fix(fixes[k], p, sizeof p);
    append_frame(stream, kMsgFix, static_cast<std::uint16_t>(k), p, n);
  }
  std::vector<nlohmann::ordered_json> lines;
  std::vector<std::string> errors;
  host::FrameStreamDecoder d([&](const nlohmann::ordered_json& j) { lines.push_back(j); },
                             [&](std::uint64_t, const std::string& e) { errors.push_back(e); });
  // The bridge (dss decode --nmea) sees them as the lines show them: no position in NMEA.
  int nmea_positions = 0, nmea_fixes = 0;
  d.on_fix = [&](const FixMessage& m) {
    ++nmea_fixes;
    if (protocol::nmea::reports_position(m)) ++nmea_positions;
  };
  d.push(stream.data(), stream.size());
  d.finish();
  EXPECT_EQ(nmea_fixes, static_cast<int>(fixes.size()));
  EXPECT_EQ(nmea_positions, 0);
  ASSERT_EQ(lines.size(), fixes.size());
  for (const auto& j : lines) {
    EXPECT_EQ(j["valid"], false) << j.dump();
    EXPECT_NE(j["error"].get<std::string>().find("implausible FIX"), std::string::npos) << j.dump();
  }
  EXPECT_NE(lines[1]["error"].get<std::string>().find("latitude"), std::string::npos);
  EXPECT_NE(lines[2]["error"].get<std::string>().find("longitude"), std::string::npos);
  EXPECT_EQ(d.counts().implausible_fixes, fixes.size());
  EXPECT_EQ(errors.size(), fixes.size());
  EXPECT_EQ(d.bad_frames(), 0u);  // the frames themselves were intact
}

TEST(FrameStreamDecoder, TimeZeroIsPrintedAndAStreamCutInsideAFrameIsCounted) {
  FixMessage m = sample_fix();
  m.t_utc_us = 0;  // app/protocol/PROTOCOL.md: µs since 1970-01-01T00:00:00Z, so 0 is that instant
  Bytes stream;
  std::uint8_t p[kMaxPayload];
  const std::size_t n = encode_fix(m, p, sizeof p);
  append_frame(stream, kMsgFix, 1, p, n);
  append_frame(stream, kMsgFix, 2, p, n);
  stream.resize(stream.size() - 7);  // the capture stopped inside the second frame
  std::vector<nlohmann::ordered_json> lines;
  std::vector<std::string> errors;
  host::FrameStreamDecoder d([&](const nlohmann::ordered_json& j) { lines.push_back(j); },
                             [&](std::uint64_t, const std::string& e) { errors.push_back(e); });
  d.push(stream.data(), stream.size());
  EXPECT_EQ(d.bad_frames(), 0u);  // not known to be cut until the stream ends
  d.finish();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0]["t"], "1970-01-01T00:00:00.000Z");
  EXPECT_EQ(lines[0]["valid"], false);  // a clock never set: outside 2000-2100, not a position
  EXPECT_EQ(lines[0]["error"], "implausible FIX: time outside 2000-2100");
  EXPECT_EQ(d.counts().unterminated, 1u);
  EXPECT_EQ(d.bad_frames(), 1u);
  ASSERT_EQ(errors.size(), 2u);  // the implausible time, then the cut
  EXPECT_NE(errors[1].find("stream ended inside a frame"), std::string::npos);
  d.finish();  // idempotent
  EXPECT_EQ(d.counts().unterminated, 1u);
}
