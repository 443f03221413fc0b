#pragma once
// CRC-32C (Castagnoli): poly 0x1EDC6F41 reflected (0x82F63B78), init 0xFFFFFFFF, xorout
// 0xFFFFFFFF; check("123456789") = 0xE3069283. Used by the block storage records and by the fix
// frame protocol. Table built at compile time (1 KiB of flash), no state.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace dss::hal {

namespace detail {
constexpr std::array<std::uint32_t, 256> make_crc32c_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
    t[i] = c;
  }
  return t;
}
inline constexpr std::array<std::uint32_t, 256> kCrc32cTable = make_crc32c_table();
}  // namespace detail

// Continues a running CRC: start with `state = 0xFFFFFFFF`, finish with `~state`.
constexpr std::uint32_t crc32c_update(std::uint32_t state, std::span<const std::uint8_t> data) {
  for (const std::uint8_t b : data) state = detail::kCrc32cTable[(state ^ b) & 0xFFu] ^ (state >> 8);
  return state;
}

constexpr std::uint32_t crc32c(std::span<const std::uint8_t> data) {
  return ~crc32c_update(0xFFFFFFFFu, data);
}

}  // namespace dss::hal
