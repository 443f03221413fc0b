#pragma once
// The transfer layer under a USB-serial bridge: what the bridge protocol (usb_bridge.hpp) needs
// from USB, and nothing more. The real implementation (usb_serial_port.cpp) runs libusb
// asynchronously so that bulk_in / bulk_out never block; tests substitute a fake that records
// control requests and scripts bulk data, stalls and unplugs. Host only.
#include <cstdint>
#include <span>

namespace dss::hal::usb {

enum class UsbStatus : std::uint8_t {
  kOk = 0,
  kBusy,      // bulk_out: the previous transfer is still in flight (nothing queued)
  kTimeout,   // control request not answered in time
  kStall,     // the device refused the request (endpoint stall / pipe error)
  kNoDevice,  // unplugged
  kError,
};

struct UsbXfer {
  UsbStatus status = UsbStatus::kOk;
  std::size_t count = 0;
};

struct ControlRequest {
  std::uint8_t request_type = 0;  // bmRequestType
  std::uint8_t request = 0;       // bRequest
  std::uint16_t value = 0;        // wValue
  std::uint16_t index = 0;        // wIndex
};

class UsbTransport {
 public:
  virtual ~UsbTransport() = default;
  // Host-to-device control request with `data` (may be empty); waits a bounded time.
  virtual UsbStatus control_out(const ControlRequest& req, std::span<const std::uint8_t> data) = 0;
  // The payload of one completed bulk-IN transfer (packet boundaries at max_packet multiples),
  // or {kOk, 0} when none has completed. Never blocks.
  virtual UsbXfer bulk_in(std::span<std::uint8_t> buf) = 0;
  // Queues one bulk-OUT transfer of up to buf.size() bytes; count = bytes taken. Never blocks.
  virtual UsbXfer bulk_out(std::span<const std::uint8_t> buf) = 0;
};

}  // namespace dss::hal::usb
