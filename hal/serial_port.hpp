#pragma once
// The byte-stream serial port every sensor driver talks through.
//
// Contract (every backend: mcu CMSDK UART, posix termios tty / pty / TCP socket, libusb bridge,
// in-memory fake):
//  - read(buf): non-blocking. Copies the bytes that have already arrived, at most buf.size().
//      {kOk, n>0}        n bytes copied
//      {kNoData, 0}      nothing has arrived (not a failure)
//      {kDisconnected,0} the device is gone; the backend tries to reopen it on later calls
//      {kError, 0}       any other failure
//  - write(data): non-blocking. Takes what fits in the transmit buffer now.
//      {kOk, n>0}        n bytes taken (n may be < data.size(): call again with the rest)
//      {kWouldBlock, 0}  nothing fits now (not a failure)
//      kDisconnected / kError as for read
//  - configure(settings): line settings (baud, data bits, parity, stop bits, flow control).
//      kUnsupported when the backend cannot do what is asked (the port keeps its old settings).
//  - discard_input(): drops what has been received but not read (used to resynchronise).
// Nothing allocates, nothing blocks (a USB control request may wait a bounded few ms in
// configure(), never in read/write).
//
// Drivers are templates over the SerialPort concept, so the firmware pays no virtual call. Host
// tools that choose the backend at run time (`dss probe`) wrap a port in SerialPortAdapter<T>
// and hand the driver an ISerialPort&.
#include <concepts>
#include <cstdint>
#include <span>

#include "hal/io_status.hpp"

namespace dss::hal {

enum class Parity : std::uint8_t { kNone, kOdd, kEven };
enum class StopBits : std::uint8_t { kOne, kTwo };
enum class FlowControl : std::uint8_t { kNone, kRtsCts };

struct LineSettings {
  std::uint32_t baud = 115200;  // any rate the backend can produce, not only the standard ones
  std::uint8_t data_bits = 8;   // 5..8
  Parity parity = Parity::kNone;
  StopBits stop_bits = StopBits::kOne;
  FlowControl flow = FlowControl::kNone;

  friend constexpr bool operator==(const LineSettings&, const LineSettings&) = default;
};

// 8N1 at `baud`, no flow control: what both sensors of the sextant use.
constexpr LineSettings line_8n1(std::uint32_t baud) { return LineSettings{baud}; }

template <typename T>
concept SerialPort = requires(T& port, std::span<std::uint8_t> rx,
                              std::span<const std::uint8_t> tx, const LineSettings& settings) {
  { port.read(rx) } -> std::same_as<IoResult>;
  { port.write(tx) } -> std::same_as<IoResult>;
  { port.configure(settings) } -> std::same_as<IoStatus>;
  { port.discard_input() } -> std::same_as<void>;
};

// Run-time polymorphic port for host tools (one virtual call per read/write, never on the
// firmware path).
class ISerialPort {
 public:
  virtual IoResult read(std::span<std::uint8_t> rx) = 0;
  virtual IoResult write(std::span<const std::uint8_t> tx) = 0;
  virtual IoStatus configure(const LineSettings& settings) = 0;
  virtual void discard_input() = 0;

 protected:
  ~ISerialPort() = default;
};
static_assert(SerialPort<ISerialPort>);

// Wraps any concrete port (held by reference) as an ISerialPort.
template <SerialPort T>
class SerialPortAdapter final : public ISerialPort {
 public:
  explicit SerialPortAdapter(T& port) : port_(port) {}
  IoResult read(std::span<std::uint8_t> rx) override { return port_.read(rx); }
  IoResult write(std::span<const std::uint8_t> tx) override { return port_.write(tx); }
  IoStatus configure(const LineSettings& settings) override { return port_.configure(settings); }
  void discard_input() override { port_.discard_input(); }

 private:
  T& port_;
};

// Writes as much of `data` as fits now, advancing `offset`. Returns kOk when everything is out,
// kWouldBlock while some remains, or the port's failure. Drivers use it to send a request across
// several polls without ever blocking.
template <SerialPort T>
IoStatus write_pending(T& port, std::span<const std::uint8_t> data, std::size_t& offset) {
  while (offset < data.size()) {
    const IoResult r = port.write(data.subspan(offset));
    if (r.status == IoStatus::kWouldBlock) return IoStatus::kWouldBlock;
    if (!r.ok()) return r.status;
    offset += r.count;
  }
  return IoStatus::kOk;
}

}  // namespace dss::hal
