#include "mcu/cmsdk_timer_clock.hpp"

namespace dss::mcu {

namespace {
constexpr std::uintptr_t kCtrl = 0x00, kValue = 0x04, kReload = 0x08;
}

void CmsdkTimerClock::start() {
  reg(kCtrl) = 0u;
  reg(kReload) = 0xFFFFFFFFu;
  reg(kValue) = 0xFFFFFFFFu;
  reg(kCtrl) = 1u;
  last_value_ = 0xFFFFFFFFu;
  ticks_ = 0;
}

std::uint64_t CmsdkTimerClock::now_ticks() const {
  const std::uint32_t v = reg(kValue);
  ticks_ += static_cast<std::uint32_t>(last_value_ - v);  // counts down; wraps modulo 2^32
  last_value_ = v;
  return ticks_;
}

std::uint64_t CmsdkTimerClock::now_us() const { return now_ticks() / ticks_per_us_; }

}  // namespace dss::mcu
