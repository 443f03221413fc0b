#include "mcu/cmsdk_uart.hpp"

namespace dss::mcu {

namespace {
constexpr std::uintptr_t kData = 0x00, kState = 0x04, kCtrl = 0x08, kBaudDiv = 0x10;
constexpr std::uint32_t kTxFull = 1u << 0, kRxFull = 1u << 1, kRxOverrun = 1u << 3;
constexpr std::uint32_t kTxEnable = 1u << 0, kRxEnable = 1u << 1;
constexpr std::uint32_t kMinBaudDiv = 16u;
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

void CmsdkUart::note_overrun() {
  if (reg(kState) & kRxOverrun) {
    reg(kState) = kRxOverrun;  // write-one-to-clear
    ++rx_overruns_;
  }
}

hal::IoResult CmsdkUart::read(std::span<std::uint8_t> rx) {
  note_overrun();
  std::size_t n = 0;
  while (n < rx.size() && try_read(rx[n])) ++n;
  if (n == 0) return {hal::IoStatus::kNoData, 0};
  return {hal::IoStatus::kOk, n};
}

hal::IoResult CmsdkUart::write(std::span<const std::uint8_t> tx) {
  const std::size_t n = write_some(tx.data(), tx.size());
  if (n == 0 && !tx.empty()) return {hal::IoStatus::kWouldBlock, 0};
  return {hal::IoStatus::kOk, n};
}

hal::IoStatus CmsdkUart::configure(const hal::LineSettings& s) {
  if (s.baud == 0) return hal::IoStatus::kInvalidArgument;
  if (s.data_bits != 8 || s.parity != hal::Parity::kNone || s.stop_bits != hal::StopBits::kOne ||
      s.flow != hal::FlowControl::kNone)
    return hal::IoStatus::kUnsupported;
  const std::uint32_t div = pclk_hz_ / s.baud;
  if (div < kMinBaudDiv) return hal::IoStatus::kUnsupported;
  enable(div);
  return hal::IoStatus::kOk;
}

void CmsdkUart::discard_input() {
  std::uint8_t b = 0;
  while (try_read(b)) {
  }
  note_overrun();
}

}  // namespace dss::mcu
