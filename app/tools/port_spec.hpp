#pragma once
// Opens the byte stream a host tool names on its command line:
//   /dev/ttyUSB0, /dev/pts/3, ...   a tty (termios, raw, any baud)
//   tcp:HOST:PORT                   a TCP socket (an emulator started with --tcp)
//   usb:VID:PID[:SERIAL]            a USB-serial bridge claimed directly (CDC-ACM or FTDI), hex ids
// Host only (heap, exceptions allowed).
#include <cstdint>
#include <memory>
#include <string>

#include "hal/serial_port.hpp"

namespace dss::tools {

class OpenPort {
 public:
  virtual ~OpenPort() = default;
  virtual hal::ISerialPort& port() = 0;
};

// Returns the open port, or nullptr with a one-line reason in `error`.
std::unique_ptr<OpenPort> open_port(const std::string& spec, const hal::LineSettings& settings,
                                    std::string& error);

}  // namespace dss::tools
