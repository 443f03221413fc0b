#pragma once
// Monotonic µs clock from a CMSDK APB timer (mps2-an500: TIMER0 at 0x40000000, counting down
// at PCLK = 25 MHz). The 32-bit counter wraps every 171.8 s; now_us() extends it to 64 bits, so
// it must be called at least that often (the superloop calls it every iteration).
// Registers: CTRL 0x00 (bit 0 enable), VALUE 0x04, RELOAD 0x08, INTSTATUS 0x0C.
#include <cstdint>

#include "hal/clock.hpp"
#include "mcu/cmsdk_uart.hpp"

namespace dss::mcu {

inline constexpr std::uintptr_t kTimer0Base = 0x40000000u;

class CmsdkTimerClock {
 public:
  explicit CmsdkTimerClock(std::uintptr_t base = kTimer0Base, std::uint32_t pclk_hz = kMps2PclkHz)
      : base_(base), ticks_per_us_(pclk_hz / 1000000u) {}

  // Starts the timer free-running from 0xFFFFFFFF.
  void start();
  std::uint64_t now_us() const;
  // Raw 64-bit tick count (PCLK cycles since start()).
  std::uint64_t now_ticks() const;

 private:
  volatile std::uint32_t& reg(std::uintptr_t offset) const {
    return *reinterpret_cast<volatile std::uint32_t*>(base_ + offset);
  }
  std::uintptr_t base_;
  std::uint32_t ticks_per_us_;
  mutable std::uint32_t last_value_ = 0xFFFFFFFFu;
  mutable std::uint64_t ticks_ = 0;
};
static_assert(hal::MonotonicClock<CmsdkTimerClock>);

}  // namespace dss::mcu
