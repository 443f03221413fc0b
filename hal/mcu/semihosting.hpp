#pragma once
// ARM semihosting (bkpt 0xAB) as QEMU implements it with -semihosting-config enable=on:
// the exit call makes the firmware's return code QEMU's exit status.
#include <cstdint>

namespace dss::mcu {

// SYS_EXIT_EXTENDED with ADP_Stopped_ApplicationExit: QEMU exits with `code`.
[[noreturn]] void semihosting_exit(int code);

// SYS_WRITE0: a NUL-terminated string to the debugger's console (QEMU's stderr).
void semihosting_write0(const char* text);

// The raw call, for further operations (files for the emulated non-volatile storage).
std::int32_t semihosting_call(std::int32_t op, const void* param);

}  // namespace dss::mcu
