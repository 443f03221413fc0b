#pragma once
// Plain-text output on a CMSDK UART for the test images (self-tests, replay): strings and
// integers without printf, which would pull in a float formatter and, in newlib-nano, malloc.
#include <cstdint>

#include "mcu/cmsdk_uart.hpp"

namespace dss::mcu {

// Busy-waits until every byte is out: only for test images, never the superloop.
inline void uart_write_text(CmsdkUart& uart, const char* s) {
  while (*s) {
    if (uart.try_write(static_cast<std::uint8_t>(*s))) ++s;
  }
}

inline void uart_write_int(CmsdkUart& uart, std::int64_t v) {
  char buf[24];
  int n = 0;
  const bool neg = v < 0;
  std::uint64_t u = neg ? 0u - static_cast<std::uint64_t>(v) : static_cast<std::uint64_t>(v);
  do {
    buf[n++] = static_cast<char>('0' + u % 10u);
    u /= 10u;
  } while (u != 0u);
  if (neg) buf[n++] = '-';
  char out[24];
  for (int i = 0; i < n; ++i) out[i] = buf[n - 1 - i];
  out[n] = '\0';
  uart_write_text(uart, out);
}

}  // namespace dss::mcu
