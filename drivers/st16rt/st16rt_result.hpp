#pragma once
// The ST-16RT tracking result (attitude, identified stars, exposure time stamp) and its codec.
// The byte layout is defined once, in st16rt_wire.hpp ([assumed]: replaceable by the vendor's).
// decode_result() checks everything a CRC cannot: version, length, star count, unit norms,
// finite values, magnitude range; on failure the output is left untouched.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "st16rt/st16rt_wire.hpp"

namespace dss::st16rt {

struct TrackedStar {
  std::uint32_t id = 0;                  // catalog id
  std::array<double, 3> v_s{0, 0, 1};    // measured apparent unit vector in F_S
  double mag = 0.0;                      // instrument magnitude
};

struct TrackerResult {
  std::uint32_t frame_counter = 0;
  std::int64_t t_exposure_us = 0;        // mid-exposure, us since 1970-01-01T00:00:00Z
  std::uint32_t exposure_us = 0;
  bool attitude_valid = false;
  std::array<double, 4> q_si{1, 0, 0, 0};  // scalar first, rotation matrix C_SI
  std::size_t n_stars = 0;
  std::array<TrackedStar, wire::kMaxResultStars> stars{};
};

enum class ResultError : std::uint8_t {
  kOk = 0,
  kBadLength,     // not 52 + 20 n bytes
  kBadVersion,
  kTooManyStars,
  kNonFinite,     // NaN or Inf anywhere
  kBadQuaternion, // not unit norm
  kBadStarVector, // not unit norm
  kBadMagnitude,  // outside [kMinMagnitude, kMaxMagnitude]
};

const char* to_string(ResultError e);

ResultError decode_result(std::span<const std::uint8_t> bytes, TrackerResult& out);

// Writes the record for `r` (n_stars clamped to kMaxResultStars); returns its length or 0 when
// `out` is too small. Used by the emulator and the tests.
std::size_t encode_result(const TrackerResult& r, std::span<std::uint8_t> out);

}  // namespace dss::st16rt
