// dss-firmware.elf: the superloop on QEMU's mps2-an500. UART0 = fix/command link, UART1 = ST-16RT,
// UART2 = Tuff Tilt, UART3 = NMEA 0183 output (docs/nmea.md); TIMER0 = the monotonic clock; settings in a host file through semihosting.
// Runs until the board is reset or powered off (QEMU killed). A failed DSS_ASSERT puts the
// superloop in its safe state and stops feeding the watchdog, which resets the board.
#include <cstdint>

#include "firmware/board_options.hpp"
#include "firmware/superloop.hpp"
#include "mcu/cmsdk_timer_clock.hpp"
#include "mcu/cmsdk_uart.hpp"
#include "mcu/cmsdk_watchdog.hpp"
#include "mcu/semihosting.hpp"
#include "mcu/semihosting_block_storage.hpp"

extern "C" std::uint32_t dss_stack_unused_bytes(void);
extern "C" int dss_stack_guard_intact(void);
extern "C" void dss_stack_guard_smash(void);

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
// The CMSDK watchdog, fed once per superloop iteration. The longest iteration is one fix or one
// settings write (tens of ms, ~120 ms with the power-cut test's slowed flash); 4 s leaves room for
// a host that deschedules QEMU, and a hung loop is reset 4 to 8 s after it stopped.
constexpr std::uint32_t kWatchdogTimeoutMs = 4000;
mcu::CmsdkWatchdog g_watchdog;
void watchdog_kick() { g_watchdog.kick(); }

#if defined(DSS_FAULT_HOOKS)
// Test image only: from assert_at_s on, an invariant of the step fails, as a corrupted state
// would make one fail (the value latched is the option's).
void fault_hook() {
  DSS_ASSERT(g_options.assert_at_s == 0 || clock_us() < 1'000'000ull * g_options.assert_at_s, g_options.assert_at_s);
}
#endif

firmware::SuperloopConfig loop_config() {
  firmware::SuperloopConfig c;
  c.stack_free_bytes = &stack_free;
  c.watchdog_kick = &watchdog_kick;
#if defined(DSS_FAULT_HOOKS)
  c.fault_hook = &fault_hook;
#endif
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

// The watchdog's first expiry (the board wires its interrupt to the NMI): the superloop has not run
// for a whole timeout. Say so and wait for the second expiry, which resets the board.
extern "C" void NMI_Handler(void) {
  mcu::semihosting_write0("dss-firmware: watchdog expired, resetting\n");
  for (;;) {
  }
}

int main() {
  g_clock.start();
  g_link.enable();
  g_tracker_uart.enable();
  g_incl_uart.enable();
  g_nmea_uart.enable(mcu::kMps2PclkHz / 9600u);  // NMEA at 9600 baud
  g_loop.attach_nmea(g_nmea_uart);
  read_cmdline();
  mcu::SemihostingBlockStorage::Options so;
  so.block_count = settings::kStoreBlocks;
  so.raw_block_size = settings::kStoreRawBlockBytes;
  so.chunk_delay_us = g_options.chunk_delay_us;
  so.clock_us = &clock_us;
  if (g_storage.open(g_options.storage, so) != hal::StorageStatus::kOk)
    mcu::semihosting_write0("dss-firmware: settings storage unavailable; defaults in use\n");
  g_loop.start();
  g_watchdog.start(kWatchdogTimeoutMs);
  for (;;) {
    g_loop.step();
#if defined(DSS_FAULT_HOOKS)
    // Test image only: a hung superloop and an overflowing stack, for the watchdog HIL test.
    if (g_options.hang_at_s != 0 && clock_us() >= 1'000'000ull * g_options.hang_at_s) {
      for (;;) {
      }
    }
    if (g_options.smash_stack_at_s != 0 && clock_us() >= 1'000'000ull * g_options.smash_stack_at_s)
      dss_stack_guard_smash();
#endif
    // The stack reached its guard band: memory below it may already be overwritten. Stop (no
    // more fixes from a corrupted state) and let the watchdog reset the board.
    if (!dss_stack_guard_intact()) {
      mcu::semihosting_write0("dss-firmware: stack guard overwritten, waiting for the watchdog\n");
      for (;;) {
      }
    }
    // A breath between iterations: every iteration polls five peripherals, and under QEMU each
    // access takes the emulator's global lock; a few hundred cycles idle let its I/O thread
    // deliver UART bytes sooner (round trip of a command 13 -> 4 ms). Costs ~1 us per iteration.
    for (int i = 0; i < 200; ++i) __asm volatile("nop");
  }
}
