// The result record: round trip, the byte table's offsets, and every rejection.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "st16rt/st16rt_result.hpp"

namespace dss::st16rt {
namespace {

TrackerResult sample(std::size_t n) {
  TrackerResult r;
  r.frame_counter = 0xA1B2C3D4u;
  r.t_exposure_us = 1'622'520'720'250'000;  // 2021-06-01T04:12:00.250Z
  r.exposure_us = 100'000;
  r.attitude_valid = true;
  const double h = std::sqrt(0.5);
  r.q_si = {h, 0.0, h, 0.0};
  r.n_stars = n;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 0.01 * static_cast<double>(i), b = -0.005 * static_cast<double>(i);
    const double nn = std::sqrt(1 + a * a + b * b);
    r.stars[i] = {static_cast<std::uint32_t>(1000 + i), {a / nn, b / nn, 1 / nn}, 1.5 + 0.25 * static_cast<double>(i)};
  }
  return r;
}

TEST(St16Result, RoundTripKeepsEveryFieldToFloatPrecision) {
  const TrackerResult r = sample(10);
  std::vector<std::uint8_t> b(wire::kMaxResultBytes);
  const std::size_t n = encode_result(r, b);
  ASSERT_EQ(n, 52u + 20u * 10u);
  b.resize(n);
  TrackerResult d;
  ASSERT_EQ(decode_result(b, d), ResultError::kOk);
  EXPECT_EQ(d.frame_counter, r.frame_counter);
  EXPECT_EQ(d.t_exposure_us, r.t_exposure_us);
  EXPECT_EQ(d.exposure_us, r.exposure_us);
  EXPECT_TRUE(d.attitude_valid);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(d.q_si[k], r.q_si[k]);  // f64 on the wire: exact
  ASSERT_EQ(d.n_stars, 10u);
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(d.stars[i].id, r.stars[i].id);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(d.stars[i].v_s[k], r.stars[i].v_s[k], 6e-8);
    EXPECT_FLOAT_EQ(static_cast<float>(d.stars[i].mag), static_cast<float>(r.stars[i].mag));
  }
}

TEST(St16Result, ByteTableOffsetsAreAsDocumented) {
  const TrackerResult r = sample(2);
  std::vector<std::uint8_t> b(wire::kMaxResultBytes);
  b.resize(encode_result(r, b));
  EXPECT_EQ(b[0], 1);     // version
  EXPECT_EQ(b[1], 0x01);  // attitude valid
  EXPECT_EQ(b[2], 2);     // n_stars
  EXPECT_EQ(b[4], 0xD4);  // frame counter, little-endian
  EXPECT_EQ(b[7], 0xA1);
  std::int64_t t = 0;
  std::memcpy(&t, &b[8], 8);  // host is little-endian
  EXPECT_EQ(t, r.t_exposure_us);
  double q0 = 0;
  std::memcpy(&q0, &b[20], 8);
  EXPECT_EQ(q0, r.q_si[0]);
  std::uint32_t id1 = 0;
  std::memcpy(&id1, &b[52 + 20], 4);
  EXPECT_EQ(id1, 1001u);
  float mag0 = 0;
  std::memcpy(&mag0, &b[52 + 16], 4);
  EXPECT_FLOAT_EQ(mag0, 1.5f);
}

// A record in a fixed buffer (vectors trip -Wnull-dereference false positives at -O3).
struct Rec {
  std::array<std::uint8_t, wire::kMaxResultBytes + 1> b{};
  std::size_t n = 0;
  std::span<const std::uint8_t> span() const { return {b.data(), n}; }
  void f32(std::size_t at, float v) { std::memcpy(b.data() + at, &v, 4); }
  void f64(std::size_t at, double v) { std::memcpy(b.data() + at, &v, 8); }
};

TEST(St16Result, EveryRejectionLeavesTheOutputUntouched) {
  Rec good;
  good.n = encode_result(sample(3), good.b);
  ASSERT_EQ(good.n, 112u);
  struct Case { const char* name; Rec r; ResultError e; };
  std::vector<Case> cases;
  { Rec r = good; r.n -= 1; cases.push_back({"short", r, ResultError::kBadLength}); }
  { Rec r = good; r.n += 1; cases.push_back({"long", r, ResultError::kBadLength}); }
  { Rec r = good; r.b[0] = 2; cases.push_back({"version", r, ResultError::kBadVersion}); }
  { Rec r = good; r.b[2] = 65; cases.push_back({"count", r, ResultError::kTooManyStars}); }
  { Rec r = good; r.f64(20, NAN); cases.push_back({"nan q", r, ResultError::kNonFinite}); }
  { Rec r = good; r.f64(20, 0.9); cases.push_back({"q norm", r, ResultError::kBadQuaternion}); }
  { Rec r = good; r.f32(52 + 4, 0.5f); cases.push_back({"v norm", r, ResultError::kBadStarVector}); }
  { Rec r = good; r.f32(52 + 8, INFINITY); cases.push_back({"inf v", r, ResultError::kNonFinite}); }
  { Rec r = good; r.f32(52 + 16, 30.0f); cases.push_back({"mag", r, ResultError::kBadMagnitude}); }
  { Rec r = good; r.n = 0; cases.push_back({"empty", r, ResultError::kBadLength}); }
  for (const Case& c : cases) {
    TrackerResult out;
    out.frame_counter = 77;
    EXPECT_EQ(decode_result(c.r.span(), out), c.e) << c.name;
    EXPECT_EQ(out.frame_counter, 77u) << c.name;
    EXPECT_EQ(out.n_stars, 0u) << c.name;
  }
}

TEST(St16Result, AnInvalidAttitudeNeedNotBeUnit) {
  TrackerResult r = sample(1);
  r.attitude_valid = false;
  r.q_si = {0, 0, 0, 0};
  std::vector<std::uint8_t> b(wire::kMaxResultBytes);
  b.resize(encode_result(r, b));
  TrackerResult d;
  ASSERT_EQ(decode_result(b, d), ResultError::kOk);
  EXPECT_FALSE(d.attitude_valid);
}

}  // namespace
}  // namespace dss::st16rt
