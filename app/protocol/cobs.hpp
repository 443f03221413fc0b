#pragma once
// Consistent Overhead Byte Stuffing (Cheshire & Baker, 1999): a frame of any bytes becomes a run
// with no 0x00, so 0x00 can end every frame and a receiver resynchronises at the next one.
// The encoder works on whole buffers; the decoder takes one byte at a time into a fixed buffer
// and keeps counters, so a superloop can feed it whatever the UART has without blocking.
#include <cstddef>
#include <cstdint>

namespace dss::protocol {

// Worst-case encoded size of n bytes, without the 0x00 delimiter: one code byte per 254 data
// bytes, at least one.
constexpr std::size_t cobs_max_encoded_size(std::size_t n) { return n + n / 254u + 1u; }

// Encodes `in` into `out` (no delimiter). Returns the encoded length, or 0 when `out` is too
// small (nothing meaningful is left in `out` then). An empty input encodes as the single byte 0x01.
std::size_t cobs_encode(const std::uint8_t* in, std::size_t n, std::uint8_t* out,
                        std::size_t capacity);

// Whole-buffer decoder (no delimiter in `in`). Returns the decoded length, or -1 when `in`
// contains 0x00, ends inside a block, or the result does not fit.
long cobs_decode(const std::uint8_t* in, std::size_t n, std::uint8_t* out, std::size_t capacity);

struct CobsCounters {
  std::uint32_t frames = 0;        // frames completed (delimiter after a well-formed run)
  std::uint32_t overruns = 0;      // frames longer than the buffer (dropped)
  std::uint32_t truncated = 0;     // delimiter inside a block (a lost or flipped byte; dropped)
  std::uint32_t empty = 0;         // lone delimiters (idle line or resync: not an error)
  std::uint32_t bytes = 0;         // every byte fed
};

enum class CobsEvent : std::uint8_t {
  kNone,       // byte consumed, frame not complete
  kFrame,      // a decoded frame is ready in data()/size() until the next push
  kOverrun,    // a frame was dropped: longer than the buffer
  kTruncated,  // a frame was dropped: ended inside a block
};

template <std::size_t Capacity>
class CobsDecoder {
 public:
  CobsEvent push(std::uint8_t byte) {
    ++counters_.bytes;
    if (ready_) {  // the previous frame's bytes are released by the next push
      ready_ = false;
      size_ = 0;
    }
    if (byte == 0x00u) return end_of_frame();
    if (discarding_) return CobsEvent::kNone;
    if (remaining_ == 0) {  // a code byte
      if (started_ && code_ != 0xFFu && !append(0x00u)) return CobsEvent::kNone;
      started_ = true;
      code_ = byte;
      remaining_ = static_cast<std::uint8_t>(byte - 1u);
      return CobsEvent::kNone;
    }
    --remaining_;
    append(byte);
    return CobsEvent::kNone;
  }

  const std::uint8_t* data() const { return buffer_; }
  std::size_t size() const { return size_; }
  const CobsCounters& counters() const { return counters_; }

 private:
  CobsEvent end_of_frame() {
    const bool was_discarding = discarding_, mid_block = remaining_ != 0, started = started_;
    discarding_ = false;
    started_ = false;
    remaining_ = 0;
    code_ = 0;
    if (was_discarding) {
      size_ = 0;
      return CobsEvent::kOverrun;  // counted when the overrun happened
    }
    if (!started) {
      ++counters_.empty;
      return CobsEvent::kNone;
    }
    if (mid_block) {
      ++counters_.truncated;
      size_ = 0;
      return CobsEvent::kTruncated;
    }
    ++counters_.frames;
    ready_ = true;
    return CobsEvent::kFrame;
  }
  bool append(std::uint8_t b) {
    if (size_ == Capacity) {
      ++counters_.overruns;
      discarding_ = true;
      size_ = 0;
      return false;
    }
    buffer_[size_++] = b;
    return true;
  }

  std::uint8_t buffer_[Capacity] = {};
  std::size_t size_ = 0;
  std::uint8_t code_ = 0;       // code byte of the current block
  std::uint8_t remaining_ = 0;  // data bytes still expected in the current block
  bool started_ = false;        // at least one code byte seen in this frame
  bool discarding_ = false;     // overrun: skip to the next delimiter
  bool ready_ = false;          // a complete frame is in buffer_
  CobsCounters counters_;
};

}  // namespace dss::protocol
