#pragma once
// Every wire-protocol assumption of the Sinclair Interplanetary ST-16RT star tracker, in one
// place. Public facts (NSP, "Nanosatellite Protocol") are marked [public]; what the public record
// does not give is marked [assumed] and is ours to define — replace those with the vendor ICD
// when it is at hand, here and nowhere else.
//
// Link [public]: RS-485 / UART, 115200 8N1.
// Frame [public]: SLIP-style, no length field:
//     C0 | dest | src | ctrl | data ... | crc_lo | crc_hi | C0
//   Inside a frame C0 is sent as DB DC and DB as DB DD. CRC-16/MCRF4XX (poly 0x1021 reflected
//   = 0x8408, init 0xFFFF, no final xor; check("123456789") = 0x6F91) over dest .. last data
//   byte, before escaping, sent little-endian.
// Control byte [public]: bit 7 poll (in a command) / final (in a reply: last frame of the
//   reply), bit 6 B (toggled by the host per new command, echoed in the reply: a retry keeps it,
//   so a late reply to an older command is recognised), bit 5 ACK (in a reply: 1 = success,
//   0 = NAK), bits 4-0 command code.
// Command codes [public]: below.
//
// [assumed] Addresses: host 0x11, tracker 0x51 (configurable in St16Config).
// [assumed] Frame size: at most kMaxFrameData data bytes per frame (a larger frame is "overlong").
// [assumed] The tracking result is read with READ FILE (0x07) whose one data byte names file
//   kResultFileId ("latest result"). The reply is one or more frames, all with the READ FILE
//   code, ACK set, final set only on the last; each frame's data is
//     u8 fragment index (0, 1, 2, ...) | up to kFragmentBytes bytes of the result
//   and the fragments concatenated form the result record below.
//
// [assumed] Result record, little-endian, floats IEEE 754:
//   offset size type  field
//        0    1  u8   layout version = 1
//        1    1  u8   flags: bit 0 attitude valid
//        2    1  u8   n_stars (0 .. kMaxResultStars)
//        3    1  u8   reserved, 0
//        4    4  u32  frame_counter (increments per exposure, wraps)
//        8    8  i64  t_exposure_us: mid-exposure time, us since 1970-01-01T00:00:00Z (UTC,
//                     POSIX), on the tracker's clock as set by the host
//       16    4  u32  exposure_us: exposure duration
//       20   32  f64  q_si[4]: Hamilton quaternion, scalar first, rotation matrix C_SI
//                     (F_I vectors into F_S); unit norm
//       52   20  per identified star i (i = 0 .. n_stars-1), at 52 + 20 i:
//                 +0 u32 catalog id
//                 +4 f32 v_x, +8 f32 v_y, +12 f32 v_z: measured apparent unit vector in F_S
//                +16 f32 magnitude (instrument visual magnitude)
//   total = 52 + 20 n_stars bytes.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace dss::st16rt::wire {

// Link.
inline constexpr std::uint32_t kBaud = 115200;

// Framing.
inline constexpr std::uint8_t kFend = 0xC0, kFesc = 0xDB, kTfend = 0xDC, kTfesc = 0xDD;

// Control byte.
inline constexpr std::uint8_t kCtrlPollFinal = 0x80;
inline constexpr std::uint8_t kCtrlB = 0x40;
inline constexpr std::uint8_t kCtrlAck = 0x20;
inline constexpr std::uint8_t kCtrlCodeMask = 0x1F;

// Command codes.
enum class Command : std::uint8_t {
  kPing = 0x00,
  kInit = 0x01,
  kPeek = 0x02,
  kPoke = 0x03,
  kDiagnostic = 0x04,
  kCrc = 0x06,
  kReadFile = 0x07,
  kWriteFile = 0x08,
  kReadEdac = 0x09,
  kWriteEdac = 0x0A,
  kGo = 0x0B,
  kImage = 0x10,
};

// Addresses and sizes [assumed].
inline constexpr std::uint8_t kDefaultHostAddress = 0x11;
inline constexpr std::uint8_t kDefaultTrackerAddress = 0x51;
inline constexpr std::size_t kMaxFrameData = 256;
inline constexpr std::size_t kFrameOverhead = 5;  // dest, src, ctrl, crc (2)
inline constexpr std::size_t kMaxFrameBytes = kFrameOverhead + kMaxFrameData;  // unescaped
inline constexpr std::size_t kMaxEncodedFrame = 2 + 2 * kMaxFrameBytes;        // worst case
inline constexpr std::uint8_t kResultFileId = 0xA0;
inline constexpr std::size_t kFragmentBytes = 240;

// Result record [assumed].
inline constexpr std::uint8_t kResultVersion = 1;
inline constexpr std::uint8_t kResultFlagAttitudeValid = 0x01;
inline constexpr std::size_t kMaxResultStars = 64;
inline constexpr std::size_t kOffVersion = 0, kOffFlags = 1, kOffNStars = 2, kOffReserved = 3;
inline constexpr std::size_t kOffFrameCounter = 4, kOffTimeUs = 8, kOffExposureUs = 16;
inline constexpr std::size_t kOffQuat = 20;
inline constexpr std::size_t kOffStars = 52, kStarBytes = 20;
inline constexpr std::size_t kStarOffId = 0, kStarOffVec = 4, kStarOffMag = 16;
inline constexpr std::size_t kMaxResultBytes = kOffStars + kStarBytes * kMaxResultStars;
constexpr std::size_t result_bytes(std::size_t n_stars) { return kOffStars + kStarBytes * n_stars; }

// Plausibility limits applied to a decoded result (a CRC-clean frame can still carry nonsense).
inline constexpr double kQuatNormTolerance = 1e-6;   // |q| - 1, f64
inline constexpr double kStarNormTolerance = 1e-5;   // |v| - 1, f32 components
inline constexpr double kMinMagnitude = -2.0, kMaxMagnitude = 17.0;

// CRC-16/MCRF4XX.
constexpr std::uint16_t crc16_update(std::uint16_t crc, std::uint8_t byte) {
  crc = static_cast<std::uint16_t>(crc ^ byte);
  for (int k = 0; k < 8; ++k)
    crc = (crc & 1u) ? static_cast<std::uint16_t>((crc >> 1) ^ 0x8408u)
                     : static_cast<std::uint16_t>(crc >> 1);
  return crc;
}
inline constexpr std::uint16_t kCrcInit = 0xFFFF;
constexpr std::uint16_t crc16_mcrf4xx(std::span<const std::uint8_t> data) {
  std::uint16_t crc = kCrcInit;
  for (const std::uint8_t b : data) crc = crc16_update(crc, b);
  return crc;
}

}  // namespace dss::st16rt::wire
