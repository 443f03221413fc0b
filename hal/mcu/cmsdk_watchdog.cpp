#include "mcu/cmsdk_watchdog.hpp"

namespace dss::mcu {

namespace {
constexpr std::uint32_t kIntEn = 1u << 0, kResEn = 1u << 1;
constexpr std::uint32_t kMaxTimeoutMs = 0xFFFFFFFFu / 25'000u;
}  // namespace

void CmsdkWatchdog::start(std::uint32_t timeout_ms) {
  if (timeout_ms == 0) timeout_ms = 1;
  if (timeout_ms > kMaxTimeoutMs) timeout_ms = kMaxTimeoutMs;
  reg(kLock) = kWatchdogUnlock;
  reg(kLoad) = timeout_ms * ticks_per_ms_;
  reg(kIntClr) = 1u;
  reg(kControl) = kIntEn | kResEn;
  reg(kLock) = 0u;
}

void CmsdkWatchdog::kick() {
  reg(kLock) = kWatchdogUnlock;
  reg(kIntClr) = 1u;
  reg(kLock) = 0u;
}

}  // namespace dss::mcu
