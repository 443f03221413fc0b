#pragma once
// CRC-32C (Castagnoli): reflected polynomial 0x82F63B78, init 0xFFFFFFFF, xorout 0xFFFFFFFF;
// check("123456789") = 0xE3069283 (DESIGN.md §5). Table-driven (1 KiB of constant data).
#include <cstddef>
#include <cstdint>

namespace dss::protocol {

inline constexpr std::uint32_t kCrc32cInit = 0xFFFFFFFFu;

// Incremental form: start from kCrc32cInit, feed chunks, finish with crc32c_final.
std::uint32_t crc32c_update(std::uint32_t state, const std::uint8_t* data, std::size_t n);
constexpr std::uint32_t crc32c_final(std::uint32_t state) { return state ^ 0xFFFFFFFFu; }

inline std::uint32_t crc32c(const std::uint8_t* data, std::size_t n) {
  return crc32c_final(crc32c_update(kCrc32cInit, data, n));
}

}  // namespace dss::protocol
