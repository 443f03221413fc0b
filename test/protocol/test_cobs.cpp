#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "protocol/cobs.hpp"

using namespace dss::protocol;
using Bytes = std::vector<std::uint8_t>;

namespace {

Bytes encode(const Bytes& in) {
  Bytes out(cobs_max_encoded_size(in.size()));
  const std::size_t n = cobs_encode(in.data(), in.size(), out.data(), out.size());
  out.resize(n);
  return out;
}

Bytes iota(int first, int last) {  // inclusive
  Bytes b;
  for (int v = first; v <= last; ++v) b.push_back(static_cast<std::uint8_t>(v));
  return b;
}

Bytes cat(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Feeds wire bytes (delimiter included) into a streaming decoder; returns every frame.
template <std::size_t N>
std::vector<Bytes> stream(CobsDecoder<N>& d, const Bytes& wire) {
  std::vector<Bytes> frames;
  for (std::uint8_t b : wire) {
    if (d.push(b) == CobsEvent::kFrame) frames.emplace_back(d.data(), d.data() + d.size());
  }
  return frames;
}

struct Vector {
  Bytes decoded, encoded;  // encoded without the delimiter
};

// The published examples of COBS (Cheshire & Baker; the encoding table on Wikipedia's page).
std::vector<Vector> published() {
  return {
      {{}, {0x01}},
      {{0x00}, {0x01, 0x01}},
      {{0x00, 0x00}, {0x01, 0x01, 0x01}},
      {{0x00, 0x11, 0x00}, {0x01, 0x02, 0x11, 0x01}},
      {{0x11, 0x22, 0x00, 0x33}, {0x03, 0x11, 0x22, 0x02, 0x33}},
      {{0x11, 0x22, 0x33, 0x44}, {0x05, 0x11, 0x22, 0x33, 0x44}},
      {{0x11, 0x00, 0x00, 0x00}, {0x02, 0x11, 0x01, 0x01, 0x01}},
      // 254 non-zero bytes: one full block, no trailing code byte.
      {iota(0x01, 0xFE), cat({0xFF}, iota(0x01, 0xFE))},
      {cat({0x00}, iota(0x01, 0xFE)), cat({0x01, 0xFF}, iota(0x01, 0xFE))},
      {iota(0x01, 0xFF), cat(cat({0xFF}, iota(0x01, 0xFE)), {0x02, 0xFF})},
      {cat(iota(0x02, 0xFF), {0x00}), cat(cat({0xFF}, iota(0x02, 0xFF)), {0x01, 0x01})},
      {cat(iota(0x03, 0xFF), {0x00, 0x01}), cat(cat({0xFE}, iota(0x03, 0xFF)), {0x02, 0x01})},
  };
}

}  // namespace

TEST(Cobs, PublishedExamplesEncode) {
  for (const Vector& v : published()) EXPECT_EQ(encode(v.decoded), v.encoded);
}

TEST(Cobs, PublishedExamplesDecodeWholeAndStreaming) {
  for (const Vector& v : published()) {
    Bytes out(300);
    const long n = cobs_decode(v.encoded.data(), v.encoded.size(), out.data(), out.size());
    ASSERT_GE(n, 0);
    out.resize(static_cast<std::size_t>(n));
    EXPECT_EQ(out, v.decoded);

    CobsDecoder<300> d;
    const auto frames = stream(d, cat(v.encoded, {0x00}));
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0], v.decoded);
  }
}

TEST(Cobs, FullBlockFollowedByRedundantCodeDecodesTheSame) {
  // Some encoders end a 254-byte run with an extra 0x01 code byte; it must decode identically.
  CobsDecoder<300> d;
  const auto frames = stream(d, cat(cat({0xFF}, iota(0x01, 0xFE)), {0x01, 0x00}));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], iota(0x01, 0xFE));
}

TEST(Cobs, RandomRoundTripsIncludingLongRunsAndZeros) {
  std::mt19937 rng(5);
  CobsDecoder<2048> d;
  for (int trial = 0; trial < 500; ++trial) {
    Bytes in(rng() % 1200);
    const int mode = trial % 3;  // 0: random, 1: no zeros (long runs), 2: mostly zeros
    for (auto& b : in) {
      b = static_cast<std::uint8_t>(rng());
      if (mode == 1 && b == 0) b = 0x55;
      if (mode == 2) b = (rng() % 8) ? 0 : b;
    }
    const Bytes enc = encode(in);
    ASSERT_LE(enc.size(), cobs_max_encoded_size(in.size()));
    for (std::uint8_t b : enc) ASSERT_NE(b, 0x00);
    const auto frames = stream(d, cat(enc, {0x00}));
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0], in);
  }
}

TEST(Cobs, EncoderRefusesASmallBuffer) {
  const Bytes in = iota(1, 100);
  Bytes out(101);
  EXPECT_EQ(cobs_encode(in.data(), in.size(), out.data(), 100), 0u);
  EXPECT_EQ(cobs_encode(in.data(), in.size(), out.data(), out.size()), 101u);
}

TEST(Cobs, DelimiterInsideABlockIsCountedAndTheNextFrameSurvives) {
  CobsDecoder<64> d;
  // 05 11 22 | 00 (cut: 2 bytes missing) then a good frame.
  const Bytes wire = {0x05, 0x11, 0x22, 0x00, 0x03, 0x11, 0x22, 0x02, 0x33, 0x00};
  CobsEvent events[10] = {};
  for (std::size_t i = 0; i < wire.size(); ++i) events[i] = d.push(wire[i]);
  EXPECT_EQ(events[3], CobsEvent::kTruncated);
  EXPECT_EQ(events[9], CobsEvent::kFrame);
  EXPECT_EQ(Bytes(d.data(), d.data() + d.size()), (Bytes{0x11, 0x22, 0x00, 0x33}));
  EXPECT_EQ(d.counters().truncated, 1u);
  EXPECT_EQ(d.counters().frames, 1u);
}

TEST(Cobs, OverrunDropsTheFrameAndResynchronises) {
  CobsDecoder<8> d;
  Bytes wire = encode(iota(1, 20));
  wire.push_back(0x00);
  const Bytes good = encode({1, 2, 3});
  wire = cat(cat(wire, good), {0x00});
  const auto frames = stream(d, wire);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], (Bytes{1, 2, 3}));
  EXPECT_EQ(d.counters().overruns, 1u);
  // Exactly capacity fits.
  CobsDecoder<8> e;
  const auto exact = stream(e, cat(encode(iota(1, 8)), {0x00}));
  ASSERT_EQ(exact.size(), 1u);
  EXPECT_EQ(exact[0], iota(1, 8));
  // A run of zeros decoding to capacity + 1 bytes overruns too.
  CobsDecoder<8> z;
  EXPECT_TRUE(stream(z, cat(encode(Bytes(9, 0)), {0x00})).empty());
  EXPECT_EQ(z.counters().overruns, 1u);
}

TEST(Cobs, IdleDelimitersAreNotFrames) {
  CobsDecoder<8> d;
  EXPECT_TRUE(stream(d, {0x00, 0x00, 0x00}).empty());
  EXPECT_EQ(d.counters().empty, 3u);
  EXPECT_EQ(d.counters().frames, 0u);
}

TEST(Cobs, WholeBufferDecoderRejectsMalformedInput) {
  Bytes out(16);
  const Bytes cut = {0x05, 0x11, 0x22};
  EXPECT_EQ(cobs_decode(cut.data(), cut.size(), out.data(), out.size()), -1);
  const Bytes zero = {0x03, 0x11, 0x00};
  EXPECT_EQ(cobs_decode(zero.data(), zero.size(), out.data(), out.size()), -1);
  const Bytes big = encode(iota(1, 40));
  EXPECT_EQ(cobs_decode(big.data(), big.size(), out.data(), out.size()), -1);
}
