#pragma once
// The frame layer of app/protocol/PROTOCOL.md: a decoded frame is
//   [0] version = 1 | [1] message id | [2..3] sequence (u16 LE) | payload | CRC-32C (u32 LE)
// with the CRC over every byte before it; on the wire it is COBS-encoded and ended by 0x00.
// FrameEncoder builds wire frames into a caller's buffer; FrameReceiver takes wire bytes one
// at a time and hands out checked frames, counting every kind of bad one.
#include <cstddef>
#include <cstdint>

#include "protocol/cobs.hpp"

namespace dss::protocol {

inline constexpr std::uint8_t kProtocolVersion = 1;
inline constexpr std::size_t kHeaderSize = 4;
inline constexpr std::size_t kCrcSize = 4;
// Largest payload of any message the project defines (the settings read-back is the largest).
inline constexpr std::size_t kMaxPayload = 400;
inline constexpr std::size_t kMaxFrameSize = kHeaderSize + kMaxPayload + kCrcSize;
// Most bytes on the wire for a frame of `payload` bytes, delimiter included.
constexpr std::size_t wire_size(std::size_t payload) {
  return cobs_max_encoded_size(kHeaderSize + payload + kCrcSize) + 1;
}
inline constexpr std::size_t kMaxWireSize = wire_size(kMaxPayload);

// Encodes one frame (header, payload, CRC, COBS, delimiter) into `out`. Returns the number of
// wire bytes, or 0 when the payload is too long or `out` too small.
std::size_t encode_frame(std::uint8_t message_id, std::uint16_t sequence,
                         const std::uint8_t* payload, std::size_t payload_size, std::uint8_t* out,
                         std::size_t capacity);

// One checked frame; `payload` points into the receiver's buffer, valid until its next push.
struct Frame {
  std::uint8_t message_id = 0;
  std::uint16_t sequence = 0;
  const std::uint8_t* payload = nullptr;
  std::size_t payload_size = 0;
};

enum class FrameError : std::uint8_t {
  kNone = 0,
  kOverrun,     // longer than kMaxFrameSize
  kTruncated,   // COBS block cut short by a delimiter (lost or flipped byte)
  kTooShort,    // fewer bytes than header + CRC
  kBadCrc,      // CRC-32C mismatch
  kBadVersion,  // version byte other than kProtocolVersion (CRC was good)
};

const char* to_string(FrameError e);

struct FrameCounters {
  std::uint32_t frames_ok = 0;
  std::uint32_t overruns = 0;
  std::uint32_t truncated = 0;
  std::uint32_t too_short = 0;
  std::uint32_t bad_crc = 0;
  std::uint32_t bad_version = 0;
  std::uint32_t bytes = 0;
  std::uint32_t bad_total() const { return overruns + truncated + too_short + bad_crc + bad_version; }
};

enum class RxEvent : std::uint8_t { kNone, kFrame, kError };

class FrameReceiver {
 public:
  // Feeds one wire byte. kFrame: frame() is valid until the next push. kError: error() says why
  // and, when the header survived, raw_message_id()/raw_sequence() give its (unverified) fields.
  RxEvent push(std::uint8_t byte);

  const Frame& frame() const { return frame_; }
  FrameError error() const { return error_; }
  bool raw_header_available() const { return raw_header_; }
  std::uint8_t raw_message_id() const { return raw_id_; }
  std::uint16_t raw_sequence() const { return raw_seq_; }
  const FrameCounters& counters() const { return counters_; }

 private:
  RxEvent fail(FrameError e);
  CobsDecoder<kMaxFrameSize> cobs_;
  Frame frame_;
  FrameError error_ = FrameError::kNone;
  bool raw_header_ = false;
  std::uint8_t raw_id_ = 0;
  std::uint16_t raw_seq_ = 0;
  FrameCounters counters_;
};

}  // namespace dss::protocol
