// The superloop's NMEA output with the emulated sensors on in-memory ports: off by default,
// every n-th fix once enabled, whole sentences only, and a full output drops whole sentences
// and counts them.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "emulators/scene.hpp"
#include "emulators/st16_device.hpp"
#include "emulators/tilt_device.hpp"
#include "firmware/superloop.hpp"
#include "hal/fake/fake_block_storage.hpp"
#include "hal/fake/fake_serial_port.hpp"
#include "hil/real_sky_source.hpp"
#include "protocol/commands.hpp"
#include "protocol/nmea.hpp"

using namespace dss;
using hal::fake::FakeBlockStorage;
using hal::fake::FakeClock;
using hal::fake::FakeSerialPort;

namespace {

using Loop = firmware::Superloop<FakeSerialPort, FakeSerialPort, FakeSerialPort, FakeClock,
                                 FakeBlockStorage, FakeSerialPort>;

// A device answering on a fake port: bytes the firmware writes go in, replies come out on time.
void wire(FakeSerialPort& port, emu::Device& dev, const FakeClock& clock) {
  port.responder = [&port, &dev, &clock](std::span<const std::uint8_t> bytes) {
    for (std::uint8_t b : bytes) dev.on_byte(b, clock.now_us());
  };
}

void deliver(FakeSerialPort& port, emu::Device& dev, std::uint64_t now) {
  dev.tick(now);
  while (!dev.outbox.empty() && dev.outbox.front().due_us <= now) {
    port.push_rx(std::span<const std::uint8_t>(dev.outbox.front().bytes));
    dev.outbox.pop_front();
  }
}

struct Bench {
  FakeSerialPort tracker, incl, link, nmea;
  FakeClock clock;
  FakeBlockStorage flash{2, 512};
  emu::SceneModel scene{emu::SceneConfig{},
                        std::make_unique<hil::RealSkySource>(hil::RealSkyConfig{}, 43.6577 * kRadPerDeg,
                                                             -79.3788 * kRadPerDeg, 0.0)};
  emu::St16Device st16{scene};
  emu::TiltDevice tilt{scene};
  Loop loop{tracker, incl, link, clock, flash};
  std::uint16_t seq = 0;

  Bench() {
    wire(tracker, st16, clock);
    wire(incl, tilt, clock);
    loop.attach_nmea(nmea);
    loop.start();
  }
  void command(std::uint8_t id, const std::uint8_t* p, std::size_t n) {
    std::uint8_t w[protocol::kMaxWireSize];
    const std::size_t k = protocol::encode_frame(id, seq++, p, n, w, sizeof w);
    link.push_rx(std::span<const std::uint8_t>(w, k));
  }
  void set_nmea(const protocol::NmeaSettings& s) {
    std::uint8_t p[16];
    command(protocol::kCmdSetNmea, p, protocol::encode_group(s, p, sizeof p));
  }
  void run_s(double seconds) {
    const auto steps = static_cast<int>(seconds * 1000);
    for (int i = 0; i < steps; ++i) {
      deliver(tracker, st16, clock.now_us());
      deliver(incl, tilt, clock.now_us());
      loop.step();
      clock.advance_us(1000);
    }
  }
  std::vector<std::string> sentences() {
    std::vector<std::string> out;
    std::string all;
    for (std::uint8_t b : nmea.take_tx()) all.push_back(static_cast<char>(b));
    std::size_t a = 0;
    for (std::size_t e; (e = all.find("\r\n", a)) != std::string::npos; a = e + 2) out.push_back(all.substr(a, e + 2 - a));
    EXPECT_EQ(a, all.size()) << "a sentence cut short";
    return out;
  }
};

}  // namespace

TEST(SuperloopNmea, OffByDefaultThenEveryFixThenEveryThird) {
  Bench b;
  b.run_s(6.0);
  const std::uint32_t fixes_off = b.loop.counters().fixes_sent;
  ASSERT_GE(fixes_off, 4u);
  EXPECT_TRUE(b.sentences().empty());
  EXPECT_EQ(b.loop.counters().nmea_sentences, 0u);

  protocol::NmeaSettings s;
  s.enabled = 1;
  b.set_nmea(s);
  b.run_s(10.0);
  const std::uint32_t fixes_on = b.loop.counters().fixes_sent - fixes_off;
  auto got = b.sentences();
  ASSERT_GE(fixes_on, 8u);
  // Sentences of the fixes since the command: the last fix's may still be queued.
  EXPECT_GE(got.size(), 4u * (fixes_on - 1));
  EXPECT_LE(got.size(), 4u * fixes_on);
  EXPECT_EQ(got[0].substr(0, 6), "$GPRMC");
  EXPECT_EQ(got[1].substr(0, 6), "$GPGGA");
  EXPECT_EQ(b.loop.counters().nmea_sentences_dropped, 0u);
  int with_position = 0;
  for (const auto& t : got)
    if (t.rfind("$GPGGA", 0) == 0 && t.find(",1,10,") != std::string::npos) ++with_position;
  EXPECT_GE(with_position, static_cast<int>(fixes_on) - 2);  // valid fixes at 10 stars

  s.every_nth = 3;
  s.sentences = protocol::nmea::mask_of(protocol::nmea::Sentence::kGga);
  s.talker[1] = 'N';
  b.set_nmea(s);
  b.run_s(0.5);
  b.sentences();  // what was queued before the change
  const std::uint32_t before = b.loop.counters().fixes_sent;
  b.run_s(12.0);
  got = b.sentences();
  const std::uint32_t fixes = b.loop.counters().fixes_sent - before;
  ASSERT_GE(fixes, 9u);
  for (const auto& t : got) EXPECT_EQ(t.substr(0, 6), "$GNGGA");
  EXPECT_GE(got.size(), fixes / 3 - 1);
  EXPECT_LE(got.size(), fixes / 3 + 1);
}

TEST(SuperloopNmea, AFullOutputDropsWholeSentencesAndCountsThem) {
  Bench b;
  b.nmea.tx_capacity = 0;  // a UART that takes nothing: the queue fills
  protocol::NmeaSettings s;
  s.enabled = 1;
  b.set_nmea(s);
  b.run_s(30.0);
  const auto& c = b.loop.counters();
  EXPECT_GT(c.nmea_sentences_dropped, 0u);
  // What the 1024-byte queue held: sentences of 28 to 82 characters.
  EXPECT_GE(c.nmea_sentences, 1024u / 82u);
  EXPECT_LE(c.nmea_sentences, 1024u / 28u);
  EXPECT_GE(c.nmea_sentences + c.nmea_sentences_dropped, 4u * (c.fixes_sent - 2));
  // Once the UART takes bytes again the queue drains whole sentences, then new ones follow.
  b.nmea.tx_capacity = SIZE_MAX;
  const std::uint32_t dropped = c.nmea_sentences_dropped;
  b.run_s(5.0);
  const auto got = b.sentences();
  EXPECT_GT(got.size(), 8u);
  for (const auto& t : got) {
    EXPECT_EQ(t[0], '$');
    EXPECT_EQ(t.substr(t.size() - 5, 1), "*");
  }
  EXPECT_EQ(b.loop.counters().nmea_sentences_dropped, dropped);
}
