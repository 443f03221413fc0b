#include "tools/port_spec.hpp"

#include <cerrno>
#include <cstring>

#include "hal/libusb/usb_serial_port.hpp"
#include "hal/posix/tcp_port.hpp"
#include "hal/posix/tty_port.hpp"

namespace dss::tools {

namespace {

template <typename P>
class Held final : public OpenPort {
 public:
  P impl;
  hal::SerialPortAdapter<P> adapter{impl};
  hal::ISerialPort& port() override { return adapter; }
};

bool parse_hex16(const std::string& s, std::uint16_t& v) {
  if (s.empty() || s.size() > 4) return false;
  char* end = nullptr;
  const unsigned long x = std::strtoul(s.c_str(), &end, 16);
  if (*end != '\0') return false;
  v = static_cast<std::uint16_t>(x);
  return true;
}

}  // namespace

std::unique_ptr<OpenPort> open_port(const std::string& spec, const hal::LineSettings& settings,
                                    std::string& error) {
  if (spec.rfind("tcp:", 0) == 0) {
    const std::string rest = spec.substr(4);
    const auto colon = rest.rfind(':');
    if (colon == std::string::npos) {
      error = "'" + spec + "': expected tcp:HOST:PORT";
      return nullptr;
    }
    const std::string host = rest.substr(0, colon), port_s = rest.substr(colon + 1);
    char* end = nullptr;
    const unsigned long port = std::strtoul(port_s.c_str(), &end, 10);
    if (port_s.empty() || *end != '\0' || port == 0 || port > 65535) {
      error = "'" + spec + "': bad TCP port '" + port_s + "'";
      return nullptr;
    }
    auto p = std::make_unique<Held<hal::posix::TcpClientPort>>();
    if (p->impl.open(host, static_cast<std::uint16_t>(port)) != hal::IoStatus::kOk) {
      error = "cannot connect to " + host + ":" + port_s + " (is the emulator running with --tcp?)";
      return nullptr;
    }
    return p;
  }
  if (spec.rfind("usb:", 0) == 0) {
    // usb:VID:PID[:SERIAL]
    std::string rest = spec.substr(4);
    std::string parts[3];
    int n = 0;
    std::size_t start = 0;
    while (n < 3) {
      const auto c = rest.find(':', start);
      parts[n++] = rest.substr(start, c == std::string::npos ? std::string::npos : c - start);
      if (c == std::string::npos) break;
      start = c + 1;
    }
    hal::usb::UsbSelector sel;
    if (n < 2 || !parse_hex16(parts[0], sel.vendor_id) || !parse_hex16(parts[1], sel.product_id)) {
      error = "'" + spec + "': expected usb:VID:PID[:SERIAL] with hexadecimal ids, e.g. usb:0403:6001";
      return nullptr;
    }
    if (n == 3) sel.serial = parts[2];
    auto p = std::make_unique<Held<hal::usb::UsbSerialPort>>();
    const hal::IoStatus st = p->impl.open(sel, settings);
    if (st != hal::IoStatus::kOk) {
      error = p->impl.last_error();
      return nullptr;
    }
    return p;
  }
  auto p = std::make_unique<Held<hal::posix::TtyPort>>();
  const hal::IoStatus st = p->impl.open(spec, settings);
  if (st != hal::IoStatus::kOk) {
    const int e = p->impl.last_errno() != 0 ? p->impl.last_errno() : errno;
    if (st == hal::IoStatus::kUnsupported) {
      error = "'" + spec + "' is not a serial port, or refuses " + std::to_string(settings.baud) + " baud 8N1";
    } else {
      error = "cannot open '" + spec + "': " + std::strerror(e);
    }
    return nullptr;
  }
  return p;
}

}  // namespace dss::tools
