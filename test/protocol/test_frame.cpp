#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "protocol/cobs.hpp"
#include "protocol/crc32c.hpp"
#include "protocol/frame.hpp"

using namespace dss::protocol;
using Bytes = std::vector<std::uint8_t>;

namespace {

Bytes wire_frame(std::uint8_t id, std::uint16_t seq, const Bytes& payload) {
  Bytes out(kMaxWireSize);
  const std::size_t n = encode_frame(id, seq, payload.data(), payload.size(), out.data(), out.size());
  out.resize(n);
  return out;
}

struct Got {
  std::vector<Frame> frames;
  std::vector<Bytes> payloads;
  std::vector<FrameError> errors;
};

Got feed(FrameReceiver& rx, const Bytes& wire) {
  Got g;
  for (std::uint8_t b : wire) {
    const RxEvent e = rx.push(b);
    if (e == RxEvent::kFrame) {
      g.frames.push_back(rx.frame());
      g.payloads.emplace_back(rx.frame().payload, rx.frame().payload + rx.frame().payload_size);
    } else if (e == RxEvent::kError) {
      g.errors.push_back(rx.error());
    }
  }
  return g;
}

}  // namespace

TEST(Frame, LayoutIsTheDesignsByteForByte) {
  const Bytes w = wire_frame(0x01, 0x1234, {0xAA, 0x00, 0xBB});
  ASSERT_FALSE(w.empty());
  EXPECT_EQ(w.back(), 0x00);
  for (std::size_t i = 0; i + 1 < w.size(); ++i) EXPECT_NE(w[i], 0x00);
  Bytes raw(64);
  const long n = cobs_decode(w.data(), w.size() - 1, raw.data(), raw.size());
  ASSERT_EQ(n, 4 + 3 + 4);
  raw.resize(static_cast<std::size_t>(n));
  EXPECT_EQ(raw[0], 1);     // version
  EXPECT_EQ(raw[1], 0x01);  // id
  EXPECT_EQ(raw[2], 0x34);  // sequence, little-endian
  EXPECT_EQ(raw[3], 0x12);
  EXPECT_EQ(raw[4], 0xAA);
  EXPECT_EQ(raw[5], 0x00);
  EXPECT_EQ(raw[6], 0xBB);
  const std::uint32_t crc = crc32c(raw.data(), 7);
  EXPECT_EQ(raw[7] | raw[8] << 8 | raw[9] << 16 | static_cast<std::uint32_t>(raw[10]) << 24, crc);
}

TEST(Frame, RoundTripBackToBackFrames) {
  Bytes stream;
  for (int k = 0; k < 5; ++k) {
    Bytes p(static_cast<std::size_t>(k * 90));
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = static_cast<std::uint8_t>(i * 7 + k);
    const Bytes w = wire_frame(static_cast<std::uint8_t>(k), static_cast<std::uint16_t>(65534 + k), p);
    stream.insert(stream.end(), w.begin(), w.end());
  }
  FrameReceiver rx;
  const Got g = feed(rx, stream);
  ASSERT_EQ(g.frames.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(g.frames[k].message_id, k);
    EXPECT_EQ(g.frames[k].sequence, static_cast<std::uint16_t>(65534 + k));  // wraps
    EXPECT_EQ(g.payloads[k].size(), static_cast<std::size_t>(k * 90));
  }
  EXPECT_EQ(rx.counters().frames_ok, 5u);
  EXPECT_EQ(rx.counters().bad_total(), 0u);
}

TEST(Frame, LargestPayloadFitsAndOneMoreIsRefused) {
  Bytes p(kMaxPayload, 0x5A);
  EXPECT_GT(wire_frame(2, 0, p).size(), 0u);
  p.push_back(1);
  EXPECT_EQ(wire_frame(2, 0, p).size(), 0u);
  Bytes small(10);
  EXPECT_EQ(encode_frame(2, 0, p.data(), 8, small.data(), small.size()), 0u);
}

TEST(Frame, EverySingleBitFlipIsCaughtAndTheLinkRecovers) {
  const Bytes good = wire_frame(0x01, 7, Bytes(48, 0x11));
  int caught = 0, total = 0;
  for (std::size_t i = 0; i + 1 < good.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      Bytes w = good;
      w[i] ^= static_cast<std::uint8_t>(1u << bit);
      w.insert(w.end(), good.begin(), good.end());  // a clean frame follows
      FrameReceiver rx;
      const Got g = feed(rx, w);
      ++total;
      // The corrupted frame never comes out as a frame; the clean one always does.
      ASSERT_GE(g.frames.size(), 1u);
      ASSERT_LE(g.frames.size(), 1u) << "byte " << i << " bit " << bit;
      EXPECT_EQ(g.payloads.back(), Bytes(48, 0x11));
      if (!g.errors.empty()) ++caught;
    }
  }
  // A flip to 0x00 splits the frame (two errors); every other flip is one error. None pass.
  EXPECT_EQ(caught, total);
}

TEST(Frame, DroppedBytesAreCaught) {
  const Bytes good = wire_frame(0x02, 1, Bytes(30, 0x42));
  for (std::size_t i = 0; i + 1 < good.size(); ++i) {
    Bytes w = good;
    w.erase(w.begin() + static_cast<long>(i));
    FrameReceiver rx;
    const Got g = feed(rx, w);
    EXPECT_TRUE(g.frames.empty()) << "dropped byte " << i;
    EXPECT_EQ(rx.counters().bad_total(), 1u);
  }
}

TEST(Frame, ShortVersionAndCrcErrorsAreTold) {
  FrameReceiver rx;
  // Too short: three bytes.
  Bytes enc(8);
  const Bytes three = {1, 2, 3};
  std::size_t n = cobs_encode(three.data(), 3, enc.data(), enc.size());
  enc.resize(n);
  enc.push_back(0);
  Got g = feed(rx, enc);
  ASSERT_EQ(g.errors.size(), 1u);
  EXPECT_EQ(g.errors[0], FrameError::kTooShort);
  // Version 2 with a good CRC.
  Bytes raw = {2, 0x01, 0, 0};
  const std::uint32_t crc = crc32c(raw.data(), raw.size());
  for (int i = 0; i < 4; ++i) raw.push_back(static_cast<std::uint8_t>(crc >> (8 * i)));
  Bytes e2(16);
  n = cobs_encode(raw.data(), raw.size(), e2.data(), e2.size());
  e2.resize(n);
  e2.push_back(0);
  g = feed(rx, e2);
  ASSERT_EQ(g.errors.size(), 1u);
  EXPECT_EQ(g.errors[0], FrameError::kBadVersion);
  // CRC mismatch: the raw header is still offered (unverified) for the NAK.
  Bytes w = wire_frame(0x13, 0xBEEF, Bytes(20, 3));
  w[10] ^= 0x40;
  g = feed(rx, w);
  ASSERT_EQ(g.errors.size(), 1u);
  EXPECT_EQ(g.errors[0], FrameError::kBadCrc);
  EXPECT_TRUE(rx.raw_header_available());
  EXPECT_EQ(rx.raw_message_id(), 0x13);
  EXPECT_EQ(rx.raw_sequence(), 0xBEEF);
  EXPECT_EQ(rx.counters().too_short, 1u);
  EXPECT_EQ(rx.counters().bad_version, 1u);
  EXPECT_EQ(rx.counters().bad_crc, 1u);
}

TEST(Frame, RandomGarbageNeverYieldsAFrameByAccident) {
  std::mt19937 rng(11);
  FrameReceiver rx;
  Bytes junk(200000);
  for (auto& b : junk) b = static_cast<std::uint8_t>(rng() % 16 == 0 ? 0 : rng());
  const Got g = feed(rx, junk);
  EXPECT_TRUE(g.frames.empty());
  EXPECT_GT(rx.counters().bad_total(), 1000u);
}
