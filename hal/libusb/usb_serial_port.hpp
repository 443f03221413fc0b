#pragma once
// A USB-serial bridge (FTDI FT232-class or any CDC-ACM device) claimed directly through libusb,
// as a hal::SerialPort: no kernel tty needed. Reads and writes never block (libusb asynchronous
// transfers, events handled with a zero timeout on each call). When the device is unplugged the
// port reports kDisconnected; it then looks for the same VID:PID[:serial] at most every
// reopen_interval_us and, once it is back, claims it again and re-applies the line settings.
// Host only.
#include <cstdint>
#include <memory>
#include <string>

#include "hal/libusb/usb_bridge.hpp"
#include "hal/serial_port.hpp"

namespace dss::hal::usb {

struct UsbSelector {
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::string serial;  // empty: the first match
};

class UsbSerialPort {
 public:
  UsbSerialPort();
  ~UsbSerialPort();
  UsbSerialPort(const UsbSerialPort&) = delete;
  UsbSerialPort& operator=(const UsbSerialPort&) = delete;

  // kDisconnected when no such device is attached (last_error() says so and lists how many USB
  // devices were seen), kError when libusb cannot start or the device cannot be claimed,
  // kUnsupported when it is neither FTDI nor CDC-ACM or refuses the settings.
  IoStatus open(const UsbSelector& sel, const LineSettings& settings);
  IoResult read(std::span<std::uint8_t> rx);
  IoResult write(std::span<const std::uint8_t> tx);
  IoStatus configure(const LineSettings& settings);
  void discard_input();

  const std::string& last_error() const { return error_; }
  BridgeCounters counters() const;
  std::uint32_t reconnects() const { return reconnects_; }
  std::uint64_t reopen_interval_us = 500'000;

 private:
  struct Impl;
  bool try_reopen();
  IoStatus attach();
  void detach();

  std::unique_ptr<Impl> impl_;
  UsbSelector sel_;
  LineSettings settings_{};
  std::string error_;
  std::uint64_t last_attempt_us_ = 0;
  std::uint32_t reconnects_ = 0;
  BridgeCounters past_{};  // counters of earlier attachments
};
static_assert(SerialPort<UsbSerialPort>);

}  // namespace dss::hal::usb
