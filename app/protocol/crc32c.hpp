#pragma once
// CRC-32C (Castagnoli) of app/protocol/PROTOCOL.md, check("123456789") = 0xE3069283: the frame protocol uses
// the one implementation of the project (hal/crc32c.hpp, shared with the block storage), here in
// pointer + length form.
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/crc32c.hpp"

namespace dss::protocol {

inline constexpr std::uint32_t kCrc32cInit = 0xFFFFFFFFu;

// Incremental form: start from kCrc32cInit, feed chunks, finish with crc32c_final.
inline std::uint32_t crc32c_update(std::uint32_t state, const std::uint8_t* data, std::size_t n) {
  return hal::crc32c_update(state, std::span<const std::uint8_t>(data, n));
}
constexpr std::uint32_t crc32c_final(std::uint32_t state) { return state ^ 0xFFFFFFFFu; }

inline std::uint32_t crc32c(const std::uint8_t* data, std::size_t n) {
  return hal::crc32c(std::span<const std::uint8_t>(data, n));
}

}  // namespace dss::protocol
