#include "protocol/cobs.hpp"

namespace dss::protocol {

std::size_t cobs_encode(const std::uint8_t* in, std::size_t n, std::uint8_t* out,
                        std::size_t capacity) {
  if (capacity == 0) return 0;
  std::size_t code_at = 0, w = 1;
  std::uint8_t code = 1;
  for (std::size_t i = 0; i < n; ++i) {
    if (in[i] == 0x00u) {
      out[code_at] = code;
      code = 1;
      code_at = w++;
      if (code_at >= capacity) return 0;
      continue;
    }
    if (w >= capacity) return 0;
    out[w++] = in[i];
    if (++code == 0xFFu) {
      out[code_at] = code;
      code = 1;
      // A full block at the very end needs no further code byte.
      if (i + 1 == n) return w;
      code_at = w++;
      if (code_at >= capacity) return 0;
    }
  }
  out[code_at] = code;
  return w;
}

long cobs_decode(const std::uint8_t* in, std::size_t n, std::uint8_t* out, std::size_t capacity) {
  std::size_t r = 0, w = 0;
  while (r < n) {
    const std::uint8_t code = in[r++];
    if (code == 0x00u) return -1;
    for (std::uint8_t k = 1; k < code; ++k) {
      if (r >= n || in[r] == 0x00u || w >= capacity) return -1;
      out[w++] = in[r++];
    }
    if (code != 0xFFu && r < n) {
      if (w >= capacity) return -1;
      out[w++] = 0x00u;
    }
  }
  return static_cast<long>(w);
}

}  // namespace dss::protocol
