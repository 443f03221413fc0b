#include "mcu/cmsdk_uart.hpp"

namespace dss::mcu {

namespace {
constexpr std::uintptr_t kData = 0x00, kState = 0x04, kCtrl = 0x08, kBaudDiv = 0x10;
constexpr std::uint32_t kTxFull = 1u << 0, kRxFull = 1u << 1;
constexpr std::uint32_t kTxEnable = 1u << 0, kRxEnable = 1u << 1;
}  // namespace

void CmsdkUart::enable(std::uint32_t bauddiv) {
  reg(kBaudDiv) = bauddiv;
  reg(kCtrl) = kTxEnable | kRxEnable;
}

bool CmsdkUart::try_write(std::uint8_t byte) {
  if (reg(kState) & kTxFull) return false;
  reg(kData) = byte;
  return true;
}

bool CmsdkUart::try_read(std::uint8_t& byte) {
  if (!(reg(kState) & kRxFull)) return false;
  byte = static_cast<std::uint8_t>(reg(kData) & 0xFFu);
  return true;
}

std::size_t CmsdkUart::write_some(const std::uint8_t* data, std::size_t n) {
  std::size_t i = 0;
  while (i < n && try_write(data[i])) ++i;
  return i;
}

}  // namespace dss::mcu
