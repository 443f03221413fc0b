#include "protocol/frame.hpp"

#include "protocol/byte_io.hpp"
#include "protocol/crc32c.hpp"

namespace dss::protocol {

std::size_t encode_frame(std::uint8_t message_id, std::uint16_t sequence,
                         const std::uint8_t* payload, std::size_t payload_size, std::uint8_t* out,
                         std::size_t capacity) {
  if (payload_size > kMaxPayload) return 0;
  std::uint8_t raw[kMaxFrameSize];
  raw[0] = kProtocolVersion;
  raw[1] = message_id;
  raw[2] = static_cast<std::uint8_t>(sequence & 0xFFu);
  raw[3] = static_cast<std::uint8_t>(sequence >> 8);
  for (std::size_t i = 0; i < payload_size; ++i) raw[kHeaderSize + i] = payload[i];
  const std::size_t body = kHeaderSize + payload_size;
  const std::uint32_t crc = crc32c(raw, body);
  ByteWriter w(raw + body, kCrcSize);
  w.u32(crc);
  const std::size_t n = cobs_encode(raw, body + kCrcSize, out, capacity);
  if (n == 0 || n >= capacity) return 0;
  out[n] = 0x00u;
  return n + 1;
}

const char* to_string(FrameError e) {
  switch (e) {
    case FrameError::kNone: return "none";
    case FrameError::kOverrun: return "frame too long";
    case FrameError::kTruncated: return "COBS block cut short";
    case FrameError::kTooShort: return "frame too short";
    case FrameError::kBadCrc: return "CRC mismatch";
    case FrameError::kBadVersion: return "unsupported protocol version";
  }
  return "unknown";
}

RxEvent FrameReceiver::fail(FrameError e) {
  error_ = e;
  return RxEvent::kError;
}

RxEvent FrameReceiver::push(std::uint8_t byte) {
  ++counters_.bytes;
  raw_header_ = false;
  const CobsEvent ev = cobs_.push(byte);
  if (ev == CobsEvent::kNone) return RxEvent::kNone;
  if (ev == CobsEvent::kOverrun) {
    ++counters_.overruns;
    return fail(FrameError::kOverrun);
  }
  if (ev == CobsEvent::kTruncated) {
    ++counters_.truncated;
    return fail(FrameError::kTruncated);
  }
  const std::uint8_t* d = cobs_.data();
  const std::size_t n = cobs_.size();
  if (n >= kHeaderSize) {
    raw_header_ = true;
    raw_id_ = d[1];
    raw_seq_ = static_cast<std::uint16_t>(d[2] | (d[3] << 8));
  }
  if (n < kHeaderSize + kCrcSize) {
    ++counters_.too_short;
    return fail(FrameError::kTooShort);
  }
  ByteReader crc_reader(d + n - kCrcSize, kCrcSize);
  if (crc32c(d, n - kCrcSize) != crc_reader.u32()) {
    ++counters_.bad_crc;
    return fail(FrameError::kBadCrc);
  }
  if (d[0] != kProtocolVersion) {
    ++counters_.bad_version;
    return fail(FrameError::kBadVersion);
  }
  ++counters_.frames_ok;
  frame_.message_id = d[1];
  frame_.sequence = raw_seq_;
  frame_.payload = d + kHeaderSize;
  frame_.payload_size = n - kHeaderSize - kCrcSize;
  error_ = FrameError::kNone;
  return RxEvent::kFrame;
}

}  // namespace dss::protocol
