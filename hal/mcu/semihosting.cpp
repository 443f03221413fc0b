#include "mcu/semihosting.hpp"

namespace dss::mcu {

std::int32_t semihosting_call(std::int32_t op, const void* param) {
  register std::int32_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = param;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void semihosting_exit(int code) {
  constexpr std::int32_t kSysExitExtended = 0x20;
  constexpr std::uint32_t kApplicationExit = 0x20026;
  const std::uint32_t block[2] = {kApplicationExit, static_cast<std::uint32_t>(code)};
  semihosting_call(kSysExitExtended, block);
  for (;;) {
  }
}

void semihosting_write0(const char* text) {
  constexpr std::int32_t kSysWrite0 = 0x04;
  semihosting_call(kSysWrite0, text);
}

}  // namespace dss::mcu

extern "C" void dss_semihosting_exit(int code) { dss::mcu::semihosting_exit(code); }
