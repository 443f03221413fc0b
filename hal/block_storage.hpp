#pragma once
// Non-volatile block storage (flash sectors, an EEPROM, a semihosting file on the emulated board,
// a file or memory on the host). The unit is a block of fixed raw size; each written block holds
// one record with its own CRC, so a torn or decayed write is reported, never returned as data.
//
// Contract (every backend):
//  - block_count(): number of blocks; payload_capacity(): payload bytes one block can hold
//    (raw block size − kBlockOverhead).
//  - read(block, out, n): copies the record's payload into `out`, sets `n` to its length.
//      kOk        record intact
//      kBlank     block erased (never written since the last erase)
//      kCorrupt   anything else: bad magic, bad length, CRC mismatch (torn write, bit rot)
//      kOutOfRange block >= block_count()
//      kTooLarge  payload longer than out.size()
//      kIoError   the medium failed
//    On any status but kOk, `out` and `n` are left untouched.
//  - write(block, payload): stores one record (erasing first where the medium needs it).
//      kTooLarge when payload.size() > payload_capacity().
//  - erase(block): makes the block blank.
// Nothing allocates. The two-slot settings store (app) builds wear-levelled, power-fail-safe
// settings on top of this by alternating between two blocks.
//
// Raw block layout (little-endian), written by encode_block() and checked by decode_block() so
// that every backend stores exactly the same bytes:
//   offset 0       u32  magic 0x42535344 ("DSSB")
//   offset 4       u16  payload length L
//   offset 6       u16  ~L (guards the length itself)
//   offset 8       L    payload
//   offset 8+L     u32  CRC-32C over bytes 0 .. 7+L
//   rest           0xFF (the erased state of flash)
// A block whose raw bytes are all 0xFF is blank.
#include <algorithm>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/crc32c.hpp"

namespace dss::hal {

enum class StorageStatus : std::uint8_t {
  kOk = 0,
  kBlank,       // erased, no record (not a failure: first boot)
  kCorrupt,     // a record is there but fails its checks
  kOutOfRange,  // no such block
  kTooLarge,    // payload does not fit (write) or the caller's buffer is too small (read)
  kIoError,     // the medium failed
};

constexpr const char* to_string(StorageStatus s) {
  switch (s) {
    case StorageStatus::kOk: return "ok";
    case StorageStatus::kBlank: return "blank";
    case StorageStatus::kCorrupt: return "corrupt";
    case StorageStatus::kOutOfRange: return "out of range";
    case StorageStatus::kTooLarge: return "too large";
    case StorageStatus::kIoError: return "I/O error";
  }
  return "unknown";
}

template <typename T>
concept BlockStorage = requires(T& s, const T& cs, std::uint32_t block, std::span<std::uint8_t> out,
                                std::span<const std::uint8_t> in, std::size_t& n) {
  { cs.block_count() } -> std::same_as<std::uint32_t>;
  { cs.payload_capacity() } -> std::same_as<std::size_t>;
  { s.read(block, out, n) } -> std::same_as<StorageStatus>;
  { s.write(block, in) } -> std::same_as<StorageStatus>;
  { s.erase(block) } -> std::same_as<StorageStatus>;
};

// Run-time polymorphic storage for host tools.
class IBlockStorage {
 public:
  virtual std::uint32_t block_count() const = 0;
  virtual std::size_t payload_capacity() const = 0;
  virtual StorageStatus read(std::uint32_t block, std::span<std::uint8_t> out, std::size_t& n) = 0;
  virtual StorageStatus write(std::uint32_t block, std::span<const std::uint8_t> payload) = 0;
  virtual StorageStatus erase(std::uint32_t block) = 0;

 protected:
  ~IBlockStorage() = default;
};
static_assert(BlockStorage<IBlockStorage>);

inline constexpr std::uint32_t kBlockMagic = 0x42535344u;  // "DSSB" little-endian
inline constexpr std::size_t kBlockOverhead = 12;          // magic, length, ~length, CRC
inline constexpr std::uint8_t kErasedByte = 0xFF;

namespace detail {
constexpr void put_u32(std::span<std::uint8_t> b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}
constexpr std::uint32_t get_u32(std::span<const std::uint8_t> b, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(b[at + i]) << (8 * i);
  return v;
}
}  // namespace detail

// Fills a whole raw block with the record for `payload`.
constexpr StorageStatus encode_block(std::span<const std::uint8_t> payload,
                                     std::span<std::uint8_t> raw) {
  if (raw.size() < kBlockOverhead || payload.size() > raw.size() - kBlockOverhead ||
      payload.size() > 0xFFFFu)
    return StorageStatus::kTooLarge;
  const auto len = static_cast<std::uint16_t>(payload.size());
  const auto inv = static_cast<std::uint16_t>(~len);
  detail::put_u32(raw, 0, kBlockMagic);
  raw[4] = static_cast<std::uint8_t>(len);
  raw[5] = static_cast<std::uint8_t>(len >> 8);
  raw[6] = static_cast<std::uint8_t>(inv);
  raw[7] = static_cast<std::uint8_t>(inv >> 8);
  std::copy(payload.begin(), payload.end(), raw.begin() + 8);
  detail::put_u32(raw, 8 + len, crc32c(std::span<const std::uint8_t>(raw.data(), 8 + len)));
  std::fill(raw.begin() + 12 + len, raw.end(), kErasedByte);
  return StorageStatus::kOk;
}

// Checks a raw block and copies its payload out; `out`/`n` untouched unless kOk.
constexpr StorageStatus decode_block(std::span<const std::uint8_t> raw, std::span<std::uint8_t> out,
                                     std::size_t& n) {
  if (std::all_of(raw.begin(), raw.end(), [](std::uint8_t b) { return b == kErasedByte; }))
    return StorageStatus::kBlank;
  if (raw.size() < kBlockOverhead || detail::get_u32(raw, 0) != kBlockMagic)
    return StorageStatus::kCorrupt;
  const std::uint16_t len = static_cast<std::uint16_t>(raw[4] | (raw[5] << 8));
  const std::uint16_t inv = static_cast<std::uint16_t>(raw[6] | (raw[7] << 8));
  if (static_cast<std::uint16_t>(~len) != inv || len > raw.size() - kBlockOverhead)
    return StorageStatus::kCorrupt;
  if (crc32c(raw.first(8 + len)) != detail::get_u32(raw, 8 + len)) return StorageStatus::kCorrupt;
  if (len > out.size()) return StorageStatus::kTooLarge;
  std::copy(raw.begin() + 8, raw.begin() + 8 + len, out.begin());
  n = len;
  return StorageStatus::kOk;
}

}  // namespace dss::hal
