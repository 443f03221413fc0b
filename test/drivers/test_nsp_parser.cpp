// NSP deframer and CRC: the public check value, escapes, and every failure type with resync.
#include <gtest/gtest.h>

#include <vector>

#include "st16rt/nsp_parser.hpp"

namespace dss::st16rt {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes encode(std::uint8_t ctrl, const Bytes& data, std::uint8_t dest = 0x11, std::uint8_t src = 0x51) {
  std::array<std::uint8_t, wire::kMaxEncodedFrame> out{};
  const std::size_t n = nsp_encode(dest, src, ctrl, data, out);
  return Bytes(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n));
}

std::vector<NspEvent> feed(NspParser& p, const Bytes& b) {
  std::vector<NspEvent> ev;
  for (auto x : b) {
    const NspEvent e = p.push(x);
    if (e != NspEvent::kNone) ev.push_back(e);
  }
  return ev;
}

TEST(NspCrc, CheckValueOfCrc16Mcrf4xx) {
  const std::uint8_t k[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(wire::crc16_mcrf4xx(k), 0x6F91);
}

TEST(NspEncode, EscapesDelimiterAndEscapeBytesAndAppendsCrcLittleEndian) {
  const Bytes f = encode(0x87, {0xC0, 0xDB, 0x01});
  // C0 | 11 51 87 | DB DC | DB DD | 01 | crc_lo crc_hi (maybe escaped) | C0
  ASSERT_GE(f.size(), 12u);
  EXPECT_EQ(f.front(), 0xC0);
  EXPECT_EQ(f.back(), 0xC0);
  EXPECT_EQ(Bytes(f.begin() + 1, f.begin() + 9), (Bytes{0x11, 0x51, 0x87, 0xDB, 0xDC, 0xDB, 0xDD, 0x01}));
  const std::uint8_t body[] = {0x11, 0x51, 0x87, 0xC0, 0xDB, 0x01};
  const std::uint16_t crc = wire::crc16_mcrf4xx(body);
  if ((crc & 0xFF) != 0xC0 && (crc & 0xFF) != 0xDB) {
    EXPECT_EQ(f[9], crc & 0xFF);
  }
  for (std::size_t i = 1; i + 1 < f.size(); ++i) EXPECT_NE(f[i], 0xC0) << i;
}

TEST(NspEncode, RefusesOversizedDataAndSmallBuffers) {
  Bytes big(wire::kMaxFrameData + 1, 0);
  std::array<std::uint8_t, wire::kMaxEncodedFrame> out{};
  EXPECT_EQ(nsp_encode(1, 2, 3, big, out), 0u);
  std::array<std::uint8_t, 4> tiny{};
  EXPECT_EQ(nsp_encode(1, 2, 3, Bytes{1, 2, 3}, tiny), 0u);
}

TEST(NspParser, RoundTripsEveryByteValue) {
  Bytes data;
  for (int i = 0; i < 256; ++i) data.push_back(static_cast<std::uint8_t>(i));
  data.resize(wire::kMaxFrameData);
  NspParser p;
  const auto ev = feed(p, encode(0xA7, data));
  ASSERT_EQ(ev, std::vector<NspEvent>{NspEvent::kFrame});
  EXPECT_EQ(p.frame().dest, 0x11);
  EXPECT_EQ(p.frame().src, 0x51);
  EXPECT_EQ(p.frame().ctrl, 0xA7);
  EXPECT_EQ(p.frame().code(), 0x07);
  EXPECT_TRUE(p.frame().poll_final());
  EXPECT_FALSE(p.frame().b_bit());
  EXPECT_TRUE(p.frame().ack());
  EXPECT_EQ(Bytes(p.frame().payload().begin(), p.frame().payload().end()), data);
}

TEST(NspParser, GarbageBeforeFirstDelimiterIsCountedAndSkipped) {
  NspParser p;
  Bytes b{0x01, 0x02, 0x03};
  const Bytes f = encode(0x80, {});
  b.insert(b.end(), f.begin(), f.end());
  EXPECT_EQ(feed(p, b), std::vector<NspEvent>{NspEvent::kFrame});
  EXPECT_EQ(p.counters().garbage_bytes, 3u);
}

TEST(NspParser, SharedAndDoubledDelimitersBothWork) {
  NspParser p;
  Bytes a = encode(0x80, {1}), b = encode(0x80, {2});
  Bytes shared = a;
  shared.insert(shared.end(), b.begin() + 1, b.end());  // closing C0 of a opens b
  EXPECT_EQ(feed(p, shared), (std::vector<NspEvent>{NspEvent::kFrame, NspEvent::kFrame}));
  Bytes doubled = a;
  doubled.insert(doubled.end(), b.begin(), b.end());
  EXPECT_EQ(feed(p, doubled), (std::vector<NspEvent>{NspEvent::kFrame, NspEvent::kFrame}));
  EXPECT_EQ(p.counters().failures(), 0u);
}

TEST(NspParser, EachFailureIsCountedAndTheNextFrameStillParses) {
  const Bytes good = encode(0x80, {9, 8, 7});
  struct Case {
    const char* name;
    Bytes bad;
    NspEvent expect;
  };
  Bytes crc_bad = good;
  crc_bad[4] ^= 0x01;
  Bytes runt{0xC0, 0x11, 0x51, 0x80, 0xC0};
  Bytes overlong{0xC0};
  overlong.insert(overlong.end(), wire::kMaxFrameBytes + 10, 0x55);
  overlong.push_back(0xC0);
  Bytes bad_escape{0xC0, 0x11, 0xDB, 0x42, 0x00, 0xC0};
  const Case cases[] = {{"crc", crc_bad, NspEvent::kCrcError},
                        {"runt", runt, NspEvent::kRunt},
                        {"overlong", overlong, NspEvent::kOverlong},
                        {"escape", bad_escape, NspEvent::kFramingError}};
  for (const Case& c : cases) {
    NspParser p;
    Bytes b = c.bad;
    b.insert(b.end(), good.begin(), good.end());
    const auto ev = feed(p, b);
    ASSERT_EQ(ev.size(), 2u) << c.name;
    EXPECT_EQ(ev[0], c.expect) << c.name;
    EXPECT_EQ(ev[1], NspEvent::kFrame) << c.name;
    EXPECT_EQ(p.counters().failures(), 1u) << c.name;
    EXPECT_EQ(p.counters().frames, 1u) << c.name;
  }
}

TEST(NspParser, TruncatedFrameMergedWithNextIsACrcErrorNotAWrongFrame) {
  const Bytes good = encode(0x80, {1, 2, 3, 4, 5, 6});
  Bytes b(good.begin(), good.begin() + 6);  // cut before its CRC and closing delimiter
  b.insert(b.end(), good.begin() + 1, good.end());  // next frame without its opening delimiter
  NspParser p;
  const auto ev = feed(p, b);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0], NspEvent::kCrcError);
}

}  // namespace
}  // namespace dss::st16rt
