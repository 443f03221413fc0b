#pragma once
// ARM CMSDK APB UART as on QEMU's mps2-an500 (UART0 at 0x40004000), polled. Registers:
// DATA 0x00, STATE 0x04 (bit 0 TX full, bit 1 RX full), CTRL 0x08 (bit 0 TX enable,
// bit 1 RX enable), INTSTATUS 0x0C, BAUDDIV 0x10.
#include <cstddef>
#include <cstdint>

namespace dss::mcu {

inline constexpr std::uintptr_t kUart0Base = 0x40004000u;
inline constexpr std::uintptr_t kUart1Base = 0x40005000u;
inline constexpr std::uintptr_t kUart2Base = 0x40006000u;

class CmsdkUart {
 public:
  explicit CmsdkUart(std::uintptr_t base) : base_(base) {}

  // Enables TX and RX; `bauddiv` = PCLK / baud (QEMU ignores it, real silicon does not).
  void enable(std::uint32_t bauddiv = 16u);
  // Non-blocking: false when the transmit holding register is full.
  bool try_write(std::uint8_t byte);
  // Non-blocking: false when no byte has arrived.
  bool try_read(std::uint8_t& byte);
  // Writes what fits now; returns the count.
  std::size_t write_some(const std::uint8_t* data, std::size_t n);

 private:
  volatile std::uint32_t& reg(std::uintptr_t offset) const {
    return *reinterpret_cast<volatile std::uint32_t*>(base_ + offset);
  }
  std::uintptr_t base_;
};

}  // namespace dss::mcu
