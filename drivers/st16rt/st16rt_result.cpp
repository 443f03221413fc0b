#include "st16rt/st16rt_result.hpp"

#include <bit>
#include <cmath>

namespace dss::st16rt {

using namespace wire;

namespace {
std::uint32_t get_u32(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | static_cast<std::uint32_t>(b[at + 1]) << 8 |
         static_cast<std::uint32_t>(b[at + 2]) << 16 | static_cast<std::uint32_t>(b[at + 3]) << 24;
}
std::uint64_t get_u64(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint64_t>(get_u32(b, at)) |
         static_cast<std::uint64_t>(get_u32(b, at + 4)) << 32;
}
double get_f32(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<double>(std::bit_cast<float>(get_u32(b, at)));
}
double get_f64(std::span<const std::uint8_t> b, std::size_t at) {
  return std::bit_cast<double>(get_u64(b, at));
}
void put_u32(std::span<std::uint8_t> b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_u64(std::span<std::uint8_t> b, std::size_t at, std::uint64_t v) {
  put_u32(b, at, static_cast<std::uint32_t>(v));
  put_u32(b, at + 4, static_cast<std::uint32_t>(v >> 32));
}
}  // namespace

const char* to_string(ResultError e) {
  switch (e) {
    case ResultError::kOk: return "ok";
    case ResultError::kBadLength: return "bad result length";
    case ResultError::kBadVersion: return "unknown result layout version";
    case ResultError::kTooManyStars: return "too many stars";
    case ResultError::kNonFinite: return "non-finite value";
    case ResultError::kBadQuaternion: return "attitude quaternion not unit";
    case ResultError::kBadStarVector: return "star vector not unit";
    case ResultError::kBadMagnitude: return "star magnitude out of range";
  }
  return "unknown";
}

ResultError decode_result(std::span<const std::uint8_t> b, TrackerResult& out) {
  if (b.size() < kOffStars) return ResultError::kBadLength;
  if (b[kOffVersion] != kResultVersion) return ResultError::kBadVersion;
  const std::size_t n = b[kOffNStars];
  if (n > kMaxResultStars) return ResultError::kTooManyStars;
  if (b.size() != result_bytes(n)) return ResultError::kBadLength;

  std::array<double, 4> q{};
  double qn = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    q[i] = get_f64(b, kOffQuat + 8 * i);
    if (!std::isfinite(q[i])) return ResultError::kNonFinite;
    qn += q[i] * q[i];
  }
  const bool att_valid = (b[kOffFlags] & kResultFlagAttitudeValid) != 0;
  if (att_valid && std::fabs(std::sqrt(qn) - 1.0) > kQuatNormTolerance)
    return ResultError::kBadQuaternion;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t at = kOffStars + kStarBytes * i;
    double vn = 0.0;
    for (std::size_t k = 0; k < 3; ++k) {
      const double c = get_f32(b, at + kStarOffVec + 4 * k);
      if (!std::isfinite(c)) return ResultError::kNonFinite;
      vn += c * c;
    }
    if (std::fabs(std::sqrt(vn) - 1.0) > kStarNormTolerance) return ResultError::kBadStarVector;
    const double m = get_f32(b, at + kStarOffMag);
    if (!std::isfinite(m)) return ResultError::kNonFinite;
    if (m < kMinMagnitude || m > kMaxMagnitude) return ResultError::kBadMagnitude;
  }
  // Everything checked: now write the output.
  out.frame_counter = get_u32(b, kOffFrameCounter);
  out.t_exposure_us = static_cast<std::int64_t>(get_u64(b, kOffTimeUs));
  out.exposure_us = get_u32(b, kOffExposureUs);
  out.attitude_valid = att_valid;
  out.q_si = q;
  out.n_stars = n;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t at = kOffStars + kStarBytes * i;
    TrackedStar& s = out.stars[i];
    s.id = get_u32(b, at + kStarOffId);
    for (std::size_t k = 0; k < 3; ++k) s.v_s[k] = get_f32(b, at + kStarOffVec + 4 * k);
    s.mag = get_f32(b, at + kStarOffMag);
  }
  return ResultError::kOk;
}

std::size_t encode_result(const TrackerResult& r, std::span<std::uint8_t> out) {
  const std::size_t n = r.n_stars < kMaxResultStars ? r.n_stars : kMaxResultStars;
  const std::size_t len = result_bytes(n);
  if (out.size() < len) return 0;
  out[kOffVersion] = kResultVersion;
  out[kOffFlags] = r.attitude_valid ? kResultFlagAttitudeValid : 0;
  out[kOffNStars] = static_cast<std::uint8_t>(n);
  out[kOffReserved] = 0;
  put_u32(out, kOffFrameCounter, r.frame_counter);
  put_u64(out, kOffTimeUs, static_cast<std::uint64_t>(r.t_exposure_us));
  put_u32(out, kOffExposureUs, r.exposure_us);
  for (std::size_t i = 0; i < 4; ++i) put_u64(out, kOffQuat + 8 * i, std::bit_cast<std::uint64_t>(r.q_si[i]));
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t at = kOffStars + kStarBytes * i;
    const TrackedStar& s = r.stars[i];
    put_u32(out, at + kStarOffId, s.id);
    for (std::size_t k = 0; k < 3; ++k)
      put_u32(out, at + kStarOffVec + 4 * k, std::bit_cast<std::uint32_t>(static_cast<float>(s.v_s[k])));
    put_u32(out, at + kStarOffMag, std::bit_cast<std::uint32_t>(static_cast<float>(s.mag)));
  }
  return len;
}

}  // namespace dss::st16rt
