#pragma once
// USB-serial bridge protocols, over any UsbTransport (no libusb here, so it is tested through a
// fake transfer layer):
//  - CDC-ACM (USB CDC PSTN subclass): class requests SET_LINE_CODING (0x20, 7 bytes: dwDTERate,
//    bCharFormat 0 = 1 stop / 2 = 2 stop, bParityType 0 none / 1 odd / 2 even, bDataBits) and
//    SET_CONTROL_LINE_STATE (0x22, bit 0 DTR, bit 1 RTS) to the communication interface;
//    data on the data interface's bulk endpoints as is.
//  - FTDI FT232-class (FT232R, FT232BM, FT-X): vendor requests (bmRequestType 0x40)
//    RESET 0x00 (wValue 0 reset, 1 purge RX, 2 purge TX), SET_MODEM_CTRL 0x01 (0x0101 DTR on,
//    0x0202 RTS on), SET_FLOW_CTRL 0x02 (wIndex high byte 0x01 = RTS/CTS), SET_BAUD_RATE 0x03
//    (divisor of 3 MHz in eighths, below), SET_DATA 0x04 (wValue bits | parity << 8 | stop << 11),
//    SET_LATENCY_TIMER 0x09 (ms). Every bulk-IN packet starts with two status bytes (modem, line:
//    0x02 overrun, 0x04 parity, 0x08 framing, 0x10 break) which are stripped and counted.
// An unplugged device (kNoDevice) is reported as IoStatus::kDisconnected.
#include <array>
#include <cstdint>
#include <span>

#include "hal/libusb/usb_transport.hpp"
#include "hal/serial_port.hpp"

namespace dss::hal::usb {

enum class BridgeKind : std::uint8_t { kCdcAcm, kFtdi };

struct BridgeConfig {
  BridgeKind kind = BridgeKind::kCdcAcm;
  std::uint16_t control_interface = 0;  // CDC: communication interface; FTDI: 0 (single port)
  std::size_t max_packet = 64;          // bulk-IN wMaxPacketSize (FTDI status every packet)
  std::uint8_t latency_ms = 2;          // FTDI latency timer
};

struct BridgeCounters {
  std::uint32_t overruns = 0;
  std::uint32_t parity_errors = 0;
  std::uint32_t framing_errors = 0;  // what a wrong baud rate produces
  std::uint32_t breaks = 0;
  std::uint32_t stalls = 0;
  std::uint32_t unplugs = 0;
};

// The FT232BM/R divisor for `baud`: wValue/wIndex of SET_BAUD_RATE and the rate it gives.
// false when the rate is out of reach (below 183 baud or above 3 Mbaud).
bool ftdi_divisor(std::uint32_t baud, std::uint16_t& value, std::uint16_t& index, std::uint32_t& actual);

// CDC line coding block for `s`.
std::array<std::uint8_t, 7> cdc_line_coding(const LineSettings& s);

class UsbBridge {
 public:
  UsbBridge(UsbTransport& t, const BridgeConfig& cfg) : t_(t), cfg_(cfg) {}

  IoStatus configure(const LineSettings& s);
  IoResult read(std::span<std::uint8_t> rx);
  IoResult write(std::span<const std::uint8_t> tx);
  void discard_input();

  const BridgeCounters& counters() const { return counters_; }
  std::uint32_t actual_baud() const { return actual_baud_; }

 private:
  IoStatus control(std::uint8_t type, std::uint8_t req, std::uint16_t value, std::uint16_t index,
                   std::span<const std::uint8_t> data = {});
  IoStatus map(UsbStatus s);
  void fill();

  UsbTransport& t_;
  BridgeConfig cfg_;
  BridgeCounters counters_{};
  std::uint32_t actual_baud_ = 0;
  std::array<std::uint8_t, 4096> in_{};  // one transfer, status bytes stripped
  std::size_t in_len_ = 0, in_off_ = 0;
};

}  // namespace dss::hal::usb
