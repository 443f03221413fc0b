#pragma once
// A serial device (/dev/ttyUSB0, /dev/ttyACM0, a pty slave /dev/pts/N) in raw 8N1 mode, non-blocking.
// configure() sets any baud rate the kernel driver accepts, standard or not, through termios2 and
// BOTHER (the rate the driver actually chose is in actual_baud()). After a disconnect (USB
// adapter pulled, pty master closed) reads and writes report kDisconnected and the port tries to
// reopen the same path at most every reopen_interval_us, re-applying the line settings; once it
// succeeds they return kOk again.
#include <cstdint>
#include <string>

#include "hal/posix/fd_port.hpp"

namespace dss::hal::posix {

class TtyPort final : public FdPort {
 public:
  // Opens `path` and applies `settings`. kDisconnected if the path cannot be opened (errno in
  // last_errno()), kUnsupported if it is not a tty or the settings are refused.
  IoStatus open(const std::string& path, const LineSettings& settings);
  IoStatus configure(const LineSettings& settings);
  using FdPort::discard_input;
  using FdPort::read;
  using FdPort::write;

  std::uint32_t actual_baud() const { return actual_baud_; }
  const std::string& path() const { return path_; }
  std::uint64_t reopen_interval_us = 200'000;
  std::uint32_t reconnects() const { return reconnects_; }

 private:
  bool try_reopen() override;
  IoStatus apply(int fd, const LineSettings& settings);

  std::string path_;
  LineSettings settings_{};
  std::uint32_t actual_baud_ = 0;
  std::uint64_t last_attempt_us_ = 0;
  std::uint32_t reconnects_ = 0;
};
static_assert(SerialPort<TtyPort>);

}  // namespace dss::hal::posix
