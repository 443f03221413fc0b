// DSS_ASSERT and the superloop's safe state (lib/core/dss_assert.hpp, app/firmware/assert_trap.hpp):
// the file id and value latched, the step unwound, then no more sensor polling or fixes, the
// command link still answering, STATUS flagged and FAULT sent at 1 Hz, the watchdog no longer fed.
#include <gtest/gtest.h>

#include <vector>

#include "core/dss_assert.hpp"
#include "firmware/superloop.hpp"
#include "hal/fake/fake_block_storage.hpp"
#include "hal/fake/fake_serial_port.hpp"
#include "host/frame_json.hpp"
#include "protocol/commands.hpp"
#include "protocol/frame.hpp"

using namespace dss;
using hal::fake::FakeBlockStorage;
using hal::fake::FakeClock;
using hal::fake::FakeSerialPort;

namespace {

using Loop = firmware::Superloop<FakeSerialPort, FakeSerialPort, FakeSerialPort, FakeClock, FakeBlockStorage>;

int g_kicks = 0;
bool g_break_invariant = false;
int g_after_assert = 0;  // incremented only if the step ran on past the failed assert
int g_assert_line = 0;
void kick() { ++g_kicks; }
void hook() {
  g_assert_line = __LINE__ + 1;
  DSS_ASSERT(!g_break_invariant, 1234);
  if (g_break_invariant) ++g_after_assert;
}

struct Msg {
  std::uint8_t id;
  std::vector<std::uint8_t> payload;
};

firmware::SuperloopConfig config() {
  firmware::SuperloopConfig c;
  c.watchdog_kick = &kick;
  c.fault_hook = &hook;
  return c;
}

struct Bench {
  FakeSerialPort tracker, incl, link;
  FakeClock clock;
  FakeBlockStorage flash{2, 512};
  Loop loop{tracker, incl, link, clock, flash, config()};
  protocol::FrameReceiver rx;
  std::uint16_t seq = 0;

  std::vector<Msg> run(int steps) {
    for (int i = 0; i < steps; ++i) {
      loop.step();
      clock.advance_us(1000);
    }
    std::vector<Msg> out;
    for (std::uint8_t b : link.take_tx())
      if (rx.push(b) == protocol::RxEvent::kFrame)
        out.push_back({rx.frame().message_id,
                       std::vector<std::uint8_t>(rx.frame().payload, rx.frame().payload + rx.frame().payload_size)});
    return out;
  }
};

int count(const std::vector<Msg>& v, std::uint8_t id) {
  int n = 0;
  for (const Msg& m : v) n += m.id == id;
  return n;
}

TEST(DssAssert, FileIdIsTheHashOfTheNameWithoutItsDirectory) {
  static_assert(source_file_id("/a/b/superloop.hpp") == source_file_id("superloop.hpp"));
  static_assert(source_file_id("superloop.hpp") != source_file_id("tx_queue.hpp"));
  EXPECT_EQ(source_file_id(""), 2166136261u);  // FNV-1a offset basis
  EXPECT_EQ(source_file_id("a"), 0xE40C292Cu);  // FNV-1a 32 of "a" (published test vector)
  EXPECT_EQ(host::firmware_source_name(source_file_id("superloop.hpp")), "superloop.hpp");
  EXPECT_EQ(host::firmware_source_name(source_file_id("no_such_file.cpp")), "");
}

TEST(DssAssert, ValuesAreClampedTo32Bits) {
  EXPECT_EQ(assert_value(), 0);
  EXPECT_EQ(assert_value(std::uint64_t{1} << 40), INT32_MAX);
  EXPECT_EQ(assert_value(-(std::int64_t{1} << 40)), INT32_MIN);
  EXPECT_EQ(assert_value(std::size_t{17}), 17);
}

TEST(DssAssert, SuperloopEntersTheSafeStateAndKeepsTheCommandLink) {
  g_kicks = g_after_assert = 0;
  g_break_invariant = false;
  Bench b;
  b.loop.start();
  std::vector<Msg> before = b.run(1500);
  EXPECT_FALSE(b.loop.faulted());
  EXPECT_EQ(g_kicks, 1500);
  EXPECT_EQ(count(before, protocol::kMsgFault), 0);
  const std::size_t tracker_writes = b.tracker.count(hal::fake::SerialOp::kWrite);

  g_break_invariant = true;
  std::vector<Msg> after = b.run(2500);
  EXPECT_TRUE(b.loop.faulted());
  EXPECT_EQ(g_after_assert, 0) << "the step went on past the failed assert";
  EXPECT_EQ(g_kicks, 1500) << "the watchdog is no longer fed";
  EXPECT_EQ(b.tracker.count(hal::fake::SerialOp::kWrite), tracker_writes) << "no sensor polled";
  EXPECT_EQ(count(after, protocol::kMsgFix), 0);
  EXPECT_GE(count(after, protocol::kMsgFault), 3);  // when it failed, then with each STATUS
  const Msg* fault = nullptr;
  const Msg* status = nullptr;
  for (const Msg& m : after) {
    if (!fault && m.id == protocol::kMsgFault) fault = &m;
    if (m.id == protocol::kMsgStatus) status = &m;
  }
  ASSERT_NE(fault, nullptr);
  protocol::FaultMessage f;
  ASSERT_TRUE(protocol::decode_fault(fault->payload.data(), fault->payload.size(), f));
  EXPECT_EQ(f.file_id, source_file_id("test_assert_trap.cpp"));
  EXPECT_EQ(f.line, g_assert_line);
  EXPECT_EQ(f.value, 1234);
  EXPECT_GE(f.assert_count, 1u);
  EXPECT_EQ(f.uptime_ms, 1500u);
  ASSERT_NE(status, nullptr);
  protocol::StatusMessage s;
  ASSERT_TRUE(protocol::decode_status(status->payload.data(), status->payload.size(), s));
  EXPECT_TRUE(s.flags & protocol::kStatusFaulted);
  EXPECT_EQ(s.assert_file_id, f.file_id);
  EXPECT_EQ(s.assert_line, f.line);
  EXPECT_EQ(s.last_error_source, static_cast<std::uint8_t>(protocol::ErrorSource::kAssert));

  // The command link still answers: GET_SETTINGS gives SETTINGS and an ACK.
  std::uint8_t wire[protocol::kMaxWireSize];
  const std::size_t k = protocol::encode_frame(protocol::kCmdGetSettings, 7, nullptr, 0, wire, sizeof wire);
  b.link.push_rx(std::span<const std::uint8_t>(wire, k));
  std::vector<Msg> reply = b.run(10);
  EXPECT_EQ(count(reply, protocol::kMsgSettings), 1);
  EXPECT_EQ(count(reply, protocol::kMsgAck), 1);
  g_break_invariant = false;
}

TEST(DssAssert, OlderStatusWithoutTheAssertFieldsStillDecodes) {
  protocol::StatusMessage s;
  s.assert_count = 1;
  std::uint8_t p[protocol::kMaxPayload];
  const std::size_t n = protocol::encode_status(s, p, sizeof p);
  protocol::StatusMessage out;
  ASSERT_TRUE(protocol::decode_status(p, n - 14, out));  // without the 14 trailing assert bytes
  EXPECT_EQ(out.assert_count, 0u);
  ASSERT_TRUE(protocol::decode_status(p, n, out));
  EXPECT_EQ(out.assert_count, 1u);
  EXPECT_FALSE(protocol::decode_status(p, n - 1, out));
}

}  // namespace
