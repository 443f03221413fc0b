#pragma once
// The calibration covariance over the link (PROTOCOL.md, 0x1D SET_CALIBRATION_COV and 0x08
// CALIBRATION_COV): its factor (settings.hpp, CalibrationCovSettings) is 105 floats, more than a
// frame's payload beside anything else, so it travels in two parts. Part 0 is checked and
// staged, part 1 completes it (then it is stored and used); part 2 clears it. The read-back
// carries the same two parts, each with the present flag.
#include <cstddef>
#include <cstdint>

#include "protocol/commands.hpp"
#include "protocol/frame.hpp"
#include "protocol/settings.hpp"

namespace dss::protocol {

inline constexpr int kCovParts = 2;
inline constexpr int kCovPartEntries[kCovParts] = {53, 52};
inline constexpr int kCovPartFirst[kCovParts] = {0, 53};
inline constexpr std::uint8_t kCovPartClear = 2;
static_assert(kCovPartEntries[0] + kCovPartEntries[1] == kCovFactorEntries);

// Part 0 of an upload, kept until part 1 completes it. Any other command, or a refused one,
// discards it.
struct CovUploadStaging {
  bool has_first = false;
  float first[kCovPartEntries[0]] = {};
  // After a completed upload: the part 1 that completed it, which alone may come again (its ACK
  // lost); a different part 1 would pair the old part 0 with a new half.
  bool completed = false;
  std::uint32_t completed_part1_crc = 0;
};

// SET_CALIBRATION_COV payloads (host side): u8 part, then that part's entries as f32; the
// clear form is the part byte alone. Return the size, 0 when `capacity` is too small.
std::size_t encode_set_calibration_cov(const CalibrationCovSettings& c, int part, std::uint8_t* out,
                                       std::size_t capacity);
std::size_t encode_clear_calibration_cov(std::uint8_t* out, std::size_t capacity);

// Decodes and checks one SET_CALIBRATION_COV against `current` (the NAK's field: 0 the part
// byte, 1 + k the part's k-th entry). Part 0 only stages; part 1 without a staged part 0 is
// `inconsistent`. On acceptance of part 1 or the clear, `next` holds the new settings.
CommandOutcome apply_set_calibration_cov(const Frame& f, const Settings& current,
                                         CovUploadStaging& staging, Settings& next);

// CALIBRATION_COV payload: u8 part, u8 present, that part's entries as f32.
inline constexpr std::size_t kCovPartPayloadMax = 2 + 4 * kCovPartEntries[0];
std::size_t encode_calibration_cov_part(const CalibrationCovSettings& c, int part, std::uint8_t* out,
                                        std::size_t capacity);

// Collects the two parts of a read-back (host side) into the covariance group.
class CovReadback {
 public:
  // False when the payload is not a well-formed part (exact length, part 0 or 1).
  bool add(const std::uint8_t* payload, std::size_t n);
  // Both parts seen with the same present flag and the whole a valid group: `out` set.
  bool result(CalibrationCovSettings& out) const;
  bool any() const { return seen_[0] || seen_[1]; }

 private:
  bool seen_[kCovParts] = {false, false};
  std::uint8_t present_[kCovParts] = {0, 0};
  CalibrationCovSettings group_;
};

}  // namespace dss::protocol
