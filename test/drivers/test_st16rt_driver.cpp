// ST-16RT polled driver against the emulated tracker on a fake port and clock: the request,
// multi-frame replies, retries, NAKs, stale replies, partial I/O, disconnects, accounting.
#include <gtest/gtest.h>

#include "emulators/st16_device.hpp"
#include "fake_link.hpp"
#include "st16rt/st16rt_driver.hpp"

namespace dss::st16rt {
namespace {

using emu::SceneConfig;
using emu::SceneModel;
using emu::St16Device;
using emu::append_result_frames;
using hal::fake::FakeSerialPort;

SceneConfig scene_cfg(int stars) {
  SceneConfig c;
  c.n_stars = stars;
  return c;
}

void expect_same(const TrackerResult& got, const TrackerResult& sent) {
  EXPECT_EQ(got.frame_counter, sent.frame_counter);
  EXPECT_EQ(got.t_exposure_us, sent.t_exposure_us);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(got.q_si[k], sent.q_si[k]);
  ASSERT_EQ(got.n_stars, sent.n_stars);
  for (std::size_t i = 0; i < got.n_stars; ++i) {
    EXPECT_EQ(got.stars[i].id, sent.stars[i].id);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got.stars[i].v_s[k], sent.stars[i].v_s[k], 1e-7);
  }
}

template <typename D>
void check_accounting(const D& drv) {
  const auto c = drv.counters();
  EXPECT_EQ(c.requests, c.results + c.lost + (drv.busy() ? 1u : 0u));
}

TEST(St16Driver, RequestFrameIsReadFileOfTheResultWithPollAndToggledB) {
  FakeSerialPort port;
  St16Driver<FakeSerialPort> drv(port);
  drv.poll(0);
  NspParser p;
  std::vector<NspFrame> frames;
  for (auto b : port.take_tx())
    if (p.push(b) == NspEvent::kFrame) frames.push_back(p.frame());
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].dest, wire::kDefaultTrackerAddress);
  EXPECT_EQ(frames[0].src, wire::kDefaultHostAddress);
  EXPECT_EQ(frames[0].code(), 0x07);
  EXPECT_TRUE(frames[0].poll_final());
  EXPECT_EQ(frames[0].data_len, 1u);
  EXPECT_EQ(frames[0].data[0], wire::kResultFileId);
  const bool b0 = frames[0].b_bit();
  // Next request (after the first is lost) toggles B.
  for (std::uint64_t t = 0; t < 2'000'000; t += 10'000) drv.poll(t);
  bool toggled = false;
  for (auto b : port.take_tx())
    if (p.push(b) == NspEvent::kFrame && p.frame().b_bit() != b0) toggled = true;
  EXPECT_TRUE(toggled);
}

TEST(St16Driver, DeliversMultiFrameResultsIntact) {
  SceneModel scene(scene_cfg(40));  // 852 bytes: 4 frames
  St16Device dev(scene);
  dev.latency_us = 2000;
  test::FakeLink link(dev);
  St16Config cfg;
  cfg.period_us = 100'000;
  St16Driver<FakeSerialPort> drv(link.port, cfg);
  int got = 0;
  link.run(drv, 1'050'000, 1000, [&](St16Event e) {
    if (e == St16Event::kResult) {
      ASSERT_LT(static_cast<std::size_t>(got), dev.sent_log.size());
      expect_same(drv.result(), dev.sent_log[static_cast<std::size_t>(got)]);
      ++got;
    }
    EXPECT_NE(e, St16Event::kLost);
  });
  EXPECT_EQ(got, 11);
  const auto c = drv.counters();
  EXPECT_EQ(c.results, 11u);
  EXPECT_EQ(c.lost + c.retries + c.timeouts + c.link.failures(), 0u);
  EXPECT_EQ(c.link.frames, 44u);
  check_accounting(drv);
}

// Before every reply a burst of wrong-baud garbage and a truncated copy of the reply (a partial
// multi-frame result): the deframer resynchronises on the next delimiter, a fragment 0 restarts
// the reassembly, and every result arrives intact, first time.
TEST(St16Driver, AGarbageBurstAndATruncatedReplyBeforeEveryReplyLoseNothing) {
  SceneModel scene(scene_cfg(40));  // 4 frames per reply
  St16Device dev(scene);
  dev.latency_us = 2000;
  emu::FaultConfig f;
  f.noise_prefix = 1.0;
  f.seed = 5;
  test::FakeLink link(dev, f);
  St16Config cfg;
  cfg.period_us = 50'000;
  St16Driver<FakeSerialPort> drv(link.port, cfg);
  std::size_t got = 0;
  link.run(drv, 2'000'000, 1000, [&](St16Event e) {
    EXPECT_NE(e, St16Event::kLost);
    if (e != St16Event::kResult) return;
    ASSERT_LT(got, dev.sent_log.size());
    expect_same(drv.result(), dev.sent_log[got]);
    ++got;
  });
  const auto c = drv.counters();
  EXPECT_GE(got, 35u);
  EXPECT_EQ(got, c.results);
  EXPECT_EQ(c.lost + c.retries, 0u);
  EXPECT_GT(c.link.failures(), got / 2);
  check_accounting(drv);
}

TEST(St16Driver, SilentTrackerIsRetriedThenReportedLost) {
  SceneModel scene(scene_cfg(5));
  St16Device dev(scene);
  emu::FaultConfig f;
  f.ignore_request = 1.0;
  test::FakeLink link(dev, f);
  St16Config cfg;
  cfg.timeout_us = 50'000;
  cfg.max_retries = 2;
  cfg.period_us = 1'000'000;
  St16Driver<FakeSerialPort> drv(link.port, cfg);
  int lost = 0;
  link.run(drv, 200'000, 1000, [&](St16Event e) { lost += e == St16Event::kLost; });
  EXPECT_EQ(lost, 1);
  const auto c = drv.counters();
  EXPECT_EQ(c.requests, 1u);
  EXPECT_EQ(c.timeouts, 3u);
  EXPECT_EQ(c.retries, 2u);
  EXPECT_EQ(c.lost, 1u);
  EXPECT_EQ(dev.requests, 3u);  // the same request, sent three times
  check_accounting(drv);
}

TEST(St16Driver, NakIsCountedAndRetried) {
  SceneModel scene(scene_cfg(5));
  St16Device dev(scene);
  emu::FaultConfig f;
  f.nak_reply = 0.5;
  f.seed = 3;
  test::FakeLink link(dev, f);
  St16Config cfg;
  cfg.period_us = 20'000;
  cfg.max_retries = 10;
  St16Driver<FakeSerialPort> drv(link.port, cfg);
  int results = 0;
  link.run(drv, 1'000'000, 1000, [&](St16Event e) { results += e == St16Event::kResult; });
  const auto c = drv.counters();
  EXPECT_GT(c.naks, 5u);
  EXPECT_EQ(c.naks, link.faults.counters().naks);
  EXPECT_EQ(c.retries, c.naks);
  EXPECT_EQ(c.lost, 0u);
  EXPECT_EQ(static_cast<std::uint32_t>(results), c.results);
  check_accounting(drv);
}

TEST(St16Driver, ReplyWithTheWrongBBitIsStaleAndIgnored) {
  FakeSerialPort port;
  St16Config cfg;
  cfg.timeout_us = 10'000;
  cfg.max_retries = 0;
  St16Driver<FakeSerialPort> drv(port, cfg);
  drv.poll(0);
  NspParser p;
  bool b = false;
  for (auto x : port.take_tx())
    if (p.push(x) == NspEvent::kFrame) b = p.frame().b_bit();
  TrackerResult r;
  r.n_stars = 0;
  r.attitude_valid = true;
  std::array<std::uint8_t, wire::kMaxResultBytes> rec{};
  const std::size_t n = encode_result(r, rec);
  std::vector<std::uint8_t> bytes;
  emu::append_result_frames(cfg.host_address, cfg.tracker_address, !b, std::span<const std::uint8_t>(rec.data(), n), bytes);
  port.push_rx(bytes);
  EXPECT_EQ(drv.poll(1000), St16Event::kNone);
  EXPECT_EQ(drv.counters().stale_replies, 1u);
  bytes.clear();
  emu::append_result_frames(cfg.host_address, cfg.tracker_address, b, std::span<const std::uint8_t>(rec.data(), n), bytes);
  port.push_rx(bytes);
  EXPECT_EQ(drv.poll(2000), St16Event::kResult);
  // Misaddressed frames are counted apart.
  bytes.clear();
  emu::append_result_frames(0x22, cfg.tracker_address, b, std::span<const std::uint8_t>(rec.data(), n), bytes);
  port.push_rx(bytes);
  drv.poll(3000);
  EXPECT_EQ(drv.counters().misaddressed, 1u);
}

TEST(St16Driver, AMissingFragmentWaitsForTheReplysFinalFrameThenRetries) {
  FakeSerialPort port;
  St16Config cfg;
  cfg.max_retries = 1;
  St16Driver<FakeSerialPort> drv(port, cfg);
  drv.poll(0);
  NspParser p;
  bool b = false;
  for (auto x : port.take_tx())
    if (p.push(x) == NspEvent::kFrame) b = p.frame().b_bit();
  TrackerResult r;
  r.attitude_valid = true;
  r.n_stars = 30;  // 652 bytes: fragments 0, 1, 2
  for (std::size_t i = 0; i < r.n_stars; ++i) r.stars[i] = {static_cast<std::uint32_t>(i), {0, 0, 1}, 5.0};
  std::array<std::uint8_t, wire::kMaxResultBytes> rec{};
  const std::size_t n = encode_result(r, rec);
  std::vector<std::uint8_t> bytes;
  append_result_frames(cfg.host_address, cfg.tracker_address, b, std::span<const std::uint8_t>(rec.data(), n), bytes);
  // Split the three frames and drop the middle one.
  std::vector<std::vector<std::uint8_t>> frames;
  for (std::size_t i = 0; i < bytes.size();) {
    std::size_t j = i + 1;
    while (bytes[j] != wire::kFend) ++j;
    frames.emplace_back(bytes.begin() + static_cast<std::ptrdiff_t>(i), bytes.begin() + static_cast<std::ptrdiff_t>(j + 1));
    i = j + 1;
  }
  ASSERT_EQ(frames.size(), 3u);
  port.push_rx(frames[0]);
  EXPECT_EQ(drv.poll(1000), St16Event::kNone);
  EXPECT_TRUE(port.take_tx().empty());
  port.push_rx(frames[2]);  // fragment 2 where 1 was due: final, so retry at once
  EXPECT_EQ(drv.poll(2000), St16Event::kNone);
  EXPECT_EQ(drv.counters().fragment_errors, 1u);
  EXPECT_EQ(drv.counters().retries, 1u);
  EXPECT_FALSE(port.take_tx().empty());
  port.push_rx(bytes);  // the retry's complete reply
  EXPECT_EQ(drv.poll(3000), St16Event::kResult);
  EXPECT_EQ(drv.result().n_stars, 30u);
}

TEST(St16Driver, PartialWritesAndOneByteReadsStillDeliver) {
  SceneModel scene(scene_cfg(12));
  St16Device dev(scene);
  test::FakeLink link(dev);
  link.port.tx_capacity = 2;
  link.port.max_read_chunk = 1;
  St16Config cfg;
  cfg.period_us = 50'000;
  St16Driver<FakeSerialPort> drv(link.port, cfg);
  int results = 0;
  link.run(drv, 500'000, 200, [&](St16Event e) { results += e == St16Event::kResult; });
  EXPECT_GE(results, 9);
  EXPECT_EQ(drv.counters().lost, 0u);
}

TEST(St16Driver, DisconnectIsReportedOnceAndReadingsResumeAfter) {
  SceneModel scene(scene_cfg(5));
  St16Device dev(scene);
  test::FakeLink link(dev);
  St16Config cfg;
  cfg.period_us = 20'000;
  cfg.timeout_us = 20'000;
  St16Driver<FakeSerialPort> drv(link.port, cfg);
  int results = 0, lost = 0;
  auto count = [&](St16Event e) { results += e == St16Event::kResult, lost += e == St16Event::kLost; };
  link.run(drv, 200'000, 1000, count);
  const int before = results;
  EXPECT_GT(before, 5);
  link.port.set_disconnected(true);
  link.run(drv, 300'000, 1000, count);
  EXPECT_TRUE(drv.disconnected());
  EXPECT_EQ(drv.counters().disconnects, 1u);
  EXPECT_GT(lost, 0);
  EXPECT_EQ(results, before);
  link.port.set_disconnected(false);
  link.run(drv, 200'000, 1000, count);
  EXPECT_FALSE(drv.disconnected());
  EXPECT_GT(results, before + 5);
  check_accounting(drv);
}

TEST(St16Driver, ABadResultBehindAGoodCrcIsRejectedAndCounted) {
  FakeSerialPort port;
  St16Config cfg;
  cfg.max_retries = 0;
  St16Driver<FakeSerialPort> drv(port, cfg);
  drv.poll(0);
  NspParser p;
  bool b = false;
  for (auto x : port.take_tx())
    if (p.push(x) == NspEvent::kFrame) b = p.frame().b_bit();
  TrackerResult r;
  r.attitude_valid = true;
  r.q_si = {0.5, 0.5, 0.5, 0.6};  // not unit
  std::array<std::uint8_t, wire::kMaxResultBytes> rec{};
  const std::size_t n = encode_result(r, rec);
  std::vector<std::uint8_t> bytes;
  emu::append_result_frames(cfg.host_address, cfg.tracker_address, b, std::span<const std::uint8_t>(rec.data(), n), bytes);
  port.push_rx(bytes);
  EXPECT_EQ(drv.poll(1000), St16Event::kLost);
  EXPECT_EQ(drv.counters().bad_results, 1u);
  EXPECT_EQ(drv.counters().last_result_error, ResultError::kBadQuaternion);
}

}  // namespace
}  // namespace dss::st16rt
