#pragma once
// Byte-at-a-time NSP deframer for the ST-16RT (wire format in st16rt_wire.hpp). Pure: no HAL, no
// heap, a fixed buffer of one frame, explicit states, a counter for every way a frame can fail.
// After a failure it discards up to the next frame delimiter and resynchronises by itself.
//
//   kHunt    before the first delimiter (or after a failure): bytes here are garbage
//   kFrame   collecting unescaped frame bytes
//   kEscape  after FESC
//   kDiscard an overlong or mis-escaped frame: skipping to the next delimiter
// A delimiter closes the frame being collected and opens the next, so "C0 f1 C0 C0 f2 C0" and
// "C0 f1 C0 f2 C0" both give two frames; an empty frame (two delimiters in a row) is idle fill.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "st16rt/st16rt_wire.hpp"

namespace dss::st16rt {

struct NspFrame {
  std::uint8_t dest = 0;
  std::uint8_t src = 0;
  std::uint8_t ctrl = 0;
  std::array<std::uint8_t, wire::kMaxFrameData> data{};
  std::size_t data_len = 0;

  std::uint8_t code() const { return ctrl & wire::kCtrlCodeMask; }
  bool poll_final() const { return (ctrl & wire::kCtrlPollFinal) != 0; }
  bool b_bit() const { return (ctrl & wire::kCtrlB) != 0; }
  bool ack() const { return (ctrl & wire::kCtrlAck) != 0; }
  std::span<const std::uint8_t> payload() const { return {data.data(), data_len}; }
};

enum class NspEvent : std::uint8_t {
  kNone,           // byte consumed, nothing complete
  kFrame,          // a CRC-clean frame is in frame()
  kCrcError,       // frame closed, CRC mismatch
  kRunt,           // frame closed with fewer than 5 bytes (dest, src, ctrl, crc)
  kOverlong,       // more than kMaxFrameBytes before the delimiter
  kFramingError,   // FESC followed by anything but TFEND / TFESC
};

struct NspCounters {
  std::uint32_t bytes = 0;
  std::uint32_t frames = 0;
  std::uint32_t crc_errors = 0;
  std::uint32_t runts = 0;
  std::uint32_t overlong = 0;
  std::uint32_t framing_errors = 0;
  std::uint32_t garbage_bytes = 0;  // outside any frame (before sync, while discarding)

  std::uint32_t failures() const { return crc_errors + runts + overlong + framing_errors; }
};

class NspParser {
 public:
  NspEvent push(std::uint8_t byte);
  // The last good frame; valid until the next push().
  const NspFrame& frame() const { return frame_; }
  const NspCounters& counters() const { return counters_; }
  // Back to hunting for a delimiter (counters kept).
  void reset() { state_ = State::kHunt, len_ = 0; }

 private:
  enum class State : std::uint8_t { kHunt, kFrame, kEscape, kDiscard };
  NspEvent close_frame();
  NspEvent append(std::uint8_t byte);

  State state_ = State::kHunt;
  std::array<std::uint8_t, wire::kMaxFrameBytes> buf_{};
  std::size_t len_ = 0;
  NspFrame frame_{};
  NspCounters counters_{};
};

// Builds one escaped frame (both delimiters included) into `out`. Returns its length, or 0 when
// `data` is longer than kMaxFrameData or `out` is too small (kMaxEncodedFrame always suffices).
std::size_t nsp_encode(std::uint8_t dest, std::uint8_t src, std::uint8_t ctrl,
                       std::span<const std::uint8_t> data, std::span<std::uint8_t> out);

}  // namespace dss::st16rt
