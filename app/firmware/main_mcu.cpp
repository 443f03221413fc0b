// dss-firmware.elf: the superloop on QEMU's mps2-an500. UART0 = fix/command link, UART1 = ST-16RT,
// UART2 = Tuff Tilt, UART3 = NMEA 0183 output (docs/nmea.md); TIMER0 = the monotonic clock; settings in a host file through semihosting.
// Runs until the board is reset or powered off (QEMU killed).
#include <cstdint>

#include "firmware/board_options.hpp"
#include "firmware/superloop.hpp"
#include "mcu/cmsdk_timer_clock.hpp"
#include "mcu/cmsdk_uart.hpp"
#include "mcu/semihosting.hpp"
#include "mcu/semihosting_block_storage.hpp"

extern "C" std::uint32_t dss_stack_unused_bytes(void);

namespace {

using namespace dss;

mcu::CmsdkUart g_link(mcu::kUart0Base);
mcu::CmsdkUart g_tracker_uart(mcu::kUart1Base);
mcu::CmsdkUart g_incl_uart(mcu::kUart2Base);
mcu::CmsdkUart g_nmea_uart(mcu::kUart3Base);
mcu::CmsdkTimerClock g_clock;
mcu::SemihostingBlockStorage g_storage;
firmware::BoardOptions g_options;
char g_cmdline[256];

std::uint64_t clock_us() { return g_clock.now_us(); }
std::uint32_t stack_free() { return dss_stack_unused_bytes(); }
std::uint32_t g_watchdog_kicks = 0;
// The board's watchdog hook: mps2-an500 as QEMU models it has no watchdog the firmware must
// feed; a real board maps this to its watchdog's reload register.
void watchdog_kick() { ++g_watchdog_kicks; }

firmware::SuperloopConfig loop_config() {
  firmware::SuperloopConfig c;
  c.stack_free_bytes = &stack_free;
  c.watchdog_kick = &watchdog_kick;
  return c;
}

using Loop = firmware::Superloop<mcu::CmsdkUart, mcu::CmsdkUart, mcu::CmsdkUart,
                                 mcu::CmsdkTimerClock, mcu::SemihostingBlockStorage, mcu::CmsdkUart>;
Loop g_loop(g_tracker_uart, g_incl_uart, g_link, g_clock, g_storage, loop_config());

void read_cmdline() {
  constexpr std::int32_t kSysGetCmdline = 0x15;
  std::uint32_t block[2] = {static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(g_cmdline)),
                            sizeof g_cmdline - 1};
  if (mcu::semihosting_call(kSysGetCmdline, block) == 0) {
    g_cmdline[block[1] < sizeof g_cmdline ? block[1] : sizeof g_cmdline - 1] = '\0';
    firmware::parse_board_options(g_cmdline, g_options);
  }
}

}  // namespace

int main() {
  g_clock.start();
  g_link.enable();
  g_tracker_uart.enable();
  g_incl_uart.enable();
  g_nmea_uart.enable(mcu::kMps2PclkHz / 9600u);  // NMEA at 9600 baud
  g_loop.attach_nmea(g_nmea_uart);
  read_cmdline();
  mcu::SemihostingBlockStorage::Options so;
  so.chunk_delay_us = g_options.chunk_delay_us;
  so.clock_us = &clock_us;
  if (g_storage.open(g_options.storage, so) != hal::StorageStatus::kOk)
    mcu::semihosting_write0("dss-firmware: settings storage unavailable; defaults in use\n");
  g_loop.start();
  for (;;) {
    g_loop.step();
    // A breath between iterations: every iteration polls five peripherals, and under QEMU each
    // access takes the emulator's global lock; a few hundred cycles idle let its I/O thread
    // deliver UART bytes sooner (round trip of a command 13 -> 4 ms). Costs ~1 us per iteration.
    for (int i = 0; i < 200; ++i) __asm volatile("nop");
  }
}
