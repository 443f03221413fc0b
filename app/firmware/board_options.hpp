#pragma once
// Start-up options of the emulated board, read from the semihosting command line (QEMU's
// `-append "..."`), as space-separated key=value words:
//   storage=PATH        host file backing the settings store (default dss-settings.bin)
//   chunk_delay_us=N    flash programming time per 32-byte chunk (default 0)
//   frame=PATH          replay build: the recorded frame to solve
//   hang_at_s=N         fault-hook test image only (dss-firmware-faults.elf): the superloop stops
//                       N s after boot, for the watchdog to reset the board
//   smash_stack_at_s=N  fault-hook test image only: overwrites the stack guard band N s after boot
//   assert_at_s=N       fault-hook test image only: a DSS_ASSERT fails in the superloop N s after boot
// Unknown words are ignored. Parsing is allocation-free into fixed buffers.
#include <cstddef>
#include <cstdint>

namespace dss::firmware {

struct BoardOptions {
  char storage[96] = "dss-settings.bin";
  char frame[96] = "";
  std::uint32_t chunk_delay_us = 0;
  std::uint32_t hang_at_s = 0;
  std::uint32_t smash_stack_at_s = 0;
  std::uint32_t assert_at_s = 0;
};

// A decimal of 1 to 7 digits into `out`; anything else leaves it unchanged.
inline void parse_u32(const char* d, std::size_t vlen, std::uint32_t& out) {
  std::uint32_t n = 0;
  bool ok = vlen > 0 && vlen <= 7;
  for (std::size_t i = 0; ok && i < vlen; ++i) {
    if (d[i] < '0' || d[i] > '9') ok = false;
    else n = n * 10u + static_cast<std::uint32_t>(d[i] - '0');
  }
  if (ok) out = n;
}

// Parses `cmdline` (NUL-terminated). Values too long for their buffer are ignored.
inline void parse_board_options(const char* cmdline, BoardOptions& o) {
  auto copy_value = [](const char* v, std::size_t n, char* dst, std::size_t cap) {
    if (n + 1 > cap) return;
    for (std::size_t i = 0; i < n; ++i) dst[i] = v[i];
    dst[n] = '\0';
  };
  const char* p = cmdline;
  while (*p) {
    while (*p == ' ') ++p;
    const char* word = p;
    while (*p && *p != ' ') ++p;
    const std::size_t len = static_cast<std::size_t>(p - word);
    auto key_is = [&](const char* key, std::size_t& vlen) -> const char* {
      std::size_t k = 0;
      while (key[k] && k < len && word[k] == key[k]) ++k;
      if (key[k] != '\0') return nullptr;
      vlen = len - k;
      return word + k;
    };
    std::size_t vlen = 0;
    if (const char* v = key_is("storage=", vlen)) {
      copy_value(v, vlen, o.storage, sizeof o.storage);
    } else if (const char* f = key_is("frame=", vlen)) {
      copy_value(f, vlen, o.frame, sizeof o.frame);
    } else if (const char* d = key_is("chunk_delay_us=", vlen)) {
      parse_u32(d, vlen, o.chunk_delay_us);
    } else if (const char* h = key_is("hang_at_s=", vlen)) {
      parse_u32(h, vlen, o.hang_at_s);
    } else if (const char* g = key_is("smash_stack_at_s=", vlen)) {
      parse_u32(g, vlen, o.smash_stack_at_s);
    } else if (const char* a = key_is("assert_at_s=", vlen)) {
      parse_u32(a, vlen, o.assert_at_s);
    }
  }
}

}  // namespace dss::firmware
