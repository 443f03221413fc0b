#pragma once
// ARM CMSDK APB UART as on QEMU's mps2-an500 (UART0 at 0x40004000), polled. Registers:
// DATA 0x00, STATE 0x04 (bit 0 TX full, bit 1 RX full, bit 2 TX overrun, bit 3 RX overrun;
// write 1 to clear an overrun), CTRL 0x08 (bit 0 TX enable, bit 1 RX enable), INTSTATUS 0x0C,
// BAUDDIV 0x10 (PCLK / baud, at least 16). The UART is fixed at 8N1 and has one byte of buffer
// each way, so the firmware must poll it faster than bytes arrive (115200 baud: every 86 us).
//
// CmsdkUart satisfies hal::SerialPort (read/write/configure/discard_input).
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/serial_port.hpp"

namespace dss::mcu {

inline constexpr std::uintptr_t kUart0Base = 0x40004000u;
inline constexpr std::uintptr_t kUart1Base = 0x40005000u;
inline constexpr std::uintptr_t kUart2Base = 0x40006000u;
inline constexpr std::uintptr_t kUart3Base = 0x40007000u;  // QEMU's 4th -serial (mps2.c: UART3)
inline constexpr std::uint32_t kMps2PclkHz = 25'000'000u;  // mps2-an500 peripheral clock

class CmsdkUart {
 public:
  explicit CmsdkUart(std::uintptr_t base, std::uint32_t pclk_hz = kMps2PclkHz)
      : base_(base), pclk_hz_(pclk_hz) {}

  // Enables TX and RX; `bauddiv` = PCLK / baud (QEMU ignores it, real silicon does not).
  void enable(std::uint32_t bauddiv = 16u);
  // Non-blocking: false when the transmit holding register is full.
  bool try_write(std::uint8_t byte);
  // Non-blocking: false when no byte has arrived.
  bool try_read(std::uint8_t& byte);
  // Writes what fits now; returns the count.
  std::size_t write_some(const std::uint8_t* data, std::size_t n);

  // hal::SerialPort.
  hal::IoResult read(std::span<std::uint8_t> rx);
  hal::IoResult write(std::span<const std::uint8_t> tx);
  // 8N1 without flow control only (kUnsupported otherwise); baud must give BAUDDIV >= 16.
  hal::IoStatus configure(const hal::LineSettings& settings);
  void discard_input();

  // Bytes lost because the receive register was overwritten before it was read.
  std::uint32_t rx_overruns() const { return rx_overruns_; }

 private:
  volatile std::uint32_t& reg(std::uintptr_t offset) const {
    return *reinterpret_cast<volatile std::uint32_t*>(base_ + offset);
  }
  void note_overrun();

  std::uintptr_t base_;
  std::uint32_t pclk_hz_;
  std::uint32_t rx_overruns_ = 0;
};
static_assert(hal::SerialPort<CmsdkUart>);

}  // namespace dss::mcu
