#include "st16rt/nsp_parser.hpp"

#include <algorithm>

#include "core/dss_assert.hpp"

namespace dss::st16rt {

using namespace wire;

NspEvent NspParser::append(std::uint8_t byte) {
  if (len_ >= buf_.size()) {
    ++counters_.overlong;
    state_ = State::kDiscard;
    len_ = 0;
    return NspEvent::kOverlong;
  }
  DSS_ASSERT(len_ < buf_.size(), len_);
  buf_[len_++] = byte;
  state_ = State::kFrame;
  return NspEvent::kNone;
}

NspEvent NspParser::close_frame() {
  const std::size_t n = len_;
  len_ = 0;
  state_ = State::kFrame;  // this delimiter also opens the next frame
  if (n == 0) return NspEvent::kNone;
  if (n < kFrameOverhead) {
    ++counters_.runts;
    return NspEvent::kRunt;
  }
  const std::uint16_t got = static_cast<std::uint16_t>(buf_[n - 2] | (buf_[n - 1] << 8));
  if (crc16_mcrf4xx(std::span<const std::uint8_t>(buf_.data(), n - 2)) != got) {
    ++counters_.crc_errors;
    return NspEvent::kCrcError;
  }
  frame_.dest = buf_[0];
  frame_.src = buf_[1];
  frame_.ctrl = buf_[2];
  frame_.data_len = n - kFrameOverhead;
  std::copy(buf_.begin() + 3, buf_.begin() + 3 + static_cast<std::ptrdiff_t>(frame_.data_len),
            frame_.data.begin());
  ++counters_.frames;
  return NspEvent::kFrame;
}

NspEvent NspParser::push(std::uint8_t byte) {
  ++counters_.bytes;
  switch (state_) {
    case State::kHunt:
      if (byte == kFend) {
        state_ = State::kFrame;
        len_ = 0;
      } else {
        ++counters_.garbage_bytes;
      }
      return NspEvent::kNone;
    case State::kDiscard:
      if (byte == kFend) {
        state_ = State::kFrame;
        len_ = 0;
      } else {
        ++counters_.garbage_bytes;
      }
      return NspEvent::kNone;
    case State::kFrame:
      if (byte == kFend) return close_frame();
      if (byte == kFesc) {
        state_ = State::kEscape;
        return NspEvent::kNone;
      }
      return append(byte);
    case State::kEscape:
      if (byte == kTfend) return append(kFend);
      if (byte == kTfesc) return append(kFesc);
      ++counters_.framing_errors;
      len_ = 0;
      if (byte == kFend) {  // the delimiter still counts: next frame starts here
        state_ = State::kFrame;
      } else {
        state_ = State::kDiscard;
      }
      return NspEvent::kFramingError;
  }
  return NspEvent::kNone;
}

std::size_t nsp_encode(std::uint8_t dest, std::uint8_t src, std::uint8_t ctrl,
                       std::span<const std::uint8_t> data, std::span<std::uint8_t> out) {
  if (data.size() > kMaxFrameData) return 0;
  std::size_t n = 0;
  bool fits = true;
  auto raw = [&](std::uint8_t b) {
    if (n < out.size()) out[n++] = b; else fits = false;
  };
  auto esc = [&](std::uint8_t b) {
    if (b == kFend) raw(kFesc), raw(kTfend);
    else if (b == kFesc) raw(kFesc), raw(kTfesc);
    else raw(b);
  };
  std::uint16_t crc = kCrcInit;
  auto body = [&](std::uint8_t b) {
    crc = crc16_update(crc, b);
    esc(b);
  };
  raw(kFend);
  body(dest);
  body(src);
  body(ctrl);
  for (const std::uint8_t b : data) body(b);
  const std::uint16_t c = crc;
  esc(static_cast<std::uint8_t>(c & 0xFFu));
  esc(static_cast<std::uint8_t>(c >> 8));
  raw(kFend);
  return fits ? n : 0;
}

}  // namespace dss::st16rt
