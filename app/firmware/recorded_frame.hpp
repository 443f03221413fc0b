#pragma once
// A recorded frame for the replay build: one tracker result (the ST-16RT record of
// st16rt_wire.hpp) and the inclinometer reading paired with it, in one little-endian file:
//   u32 magic "DSSF" | u16 record length L | L bytes tracker record | f64 x_deg | f64 y_deg |
//   f64 temp_c
// Written by `dss hil --record-frame`, read by dss-replay.elf through semihosting.
#include <cstddef>
#include <cstdint>
#include <span>

#include "protocol/byte_io.hpp"
#include "st16rt/st16rt_result.hpp"

namespace dss::firmware {

inline constexpr std::uint32_t kRecordedFrameMagic = 0x46535344u;  // "DSSF"
inline constexpr std::size_t kMaxRecordedFrame = 4 + 2 + st16rt::wire::kMaxResultBytes + 24;

struct RecordedFrame {
  st16rt::TrackerResult tracker{};
  double x_deg = 0.0, y_deg = 0.0, temp_c = 20.0;
};

// Returns the file size, 0 when `out` is too small or the record does not encode.
inline std::size_t write_recorded_frame(const RecordedFrame& f, std::uint8_t* out, std::size_t cap) {
  std::uint8_t rec[st16rt::wire::kMaxResultBytes];
  const std::size_t n = st16rt::encode_result(f.tracker, std::span<std::uint8_t>(rec, sizeof rec));
  if (n == 0) return 0;
  protocol::ByteWriter w(out, cap);
  w.u32(kRecordedFrameMagic);
  w.u16(static_cast<std::uint16_t>(n));
  for (std::size_t i = 0; i < n; ++i) w.u8(rec[i]);
  w.f64(f.x_deg);
  w.f64(f.y_deg);
  w.f64(f.temp_c);
  return w.ok() ? w.size() : 0;
}

inline bool read_recorded_frame(const std::uint8_t* data, std::size_t n, RecordedFrame& out) {
  protocol::ByteReader r(data, n);
  if (r.u32() != kRecordedFrameMagic) return false;
  const std::uint16_t len = r.u16();
  if (!r.ok() || r.remaining() != static_cast<std::size_t>(len) + 24) return false;
  const std::uint8_t* rec = data + 6;
  RecordedFrame f;
  if (st16rt::decode_result(std::span<const std::uint8_t>(rec, len), f.tracker) != st16rt::ResultError::kOk)
    return false;
  protocol::ByteReader tail(rec + len, 24);
  f.x_deg = tail.f64();
  f.y_deg = tail.f64();
  f.temp_c = tail.f64();
  if (!tail.done()) return false;
  out = f;
  return true;
}

}  // namespace dss::firmware
