#pragma once
// ARM CMSDK APB watchdog (DDI0479C), as QEMU 7.2 models it on mps2-an500: at 0x40008000, counting
// down at WDOGCLK = 25 MHz. Registers: LOAD 0x00, VALUE 0x04, CONTROL 0x08 (bit 0 INTEN: runs the
// counter and raises the interrupt, bit 1 RESEN: reset on the second expiry), INTCLR 0x0C (any
// write clears the interrupt and reloads the counter), RIS 0x10, LOCK 0xC00 (0x1ACCE551 unlocks,
// anything else locks the other registers).
// The counter reaching zero raises the interrupt (the board wires it to the NMI) and reloads;
// reaching zero again with the interrupt still pending resets the board. So a superloop that stops
// calling kick() is reset between one and two timeouts later.
#include <cstdint>

namespace dss::mcu {

inline constexpr std::uintptr_t kWatchdogBase = 0x40008000u;
inline constexpr std::uint32_t kWatchdogUnlock = 0x1ACCE551u;

class CmsdkWatchdog {
 public:
  explicit CmsdkWatchdog(std::uintptr_t base = kWatchdogBase, std::uint32_t wdogclk_hz = 25'000'000u)
      : base_(base), ticks_per_ms_(wdogclk_hz / 1000u) {}

  // Loads timeout_ms (at most 171 s at 25 MHz), enables the interrupt and the reset, locks.
  void start(std::uint32_t timeout_ms);
  // Reloads the counter; called once per superloop iteration.
  void kick();
  bool interrupt_pending() const { return (reg(kRis) & 1u) != 0; }

 private:
  static constexpr std::uintptr_t kLoad = 0x00, kControl = 0x08, kIntClr = 0x0C, kRis = 0x10,
                                  kLock = 0xC00;
  volatile std::uint32_t& reg(std::uintptr_t offset) const {
    return *reinterpret_cast<volatile std::uint32_t*>(base_ + offset);
  }
  std::uintptr_t base_;
  std::uint32_t ticks_per_ms_;
};

}  // namespace dss::mcu
